// What every SVG picture of the project shares: escaping text for XML, and writing a document
// to a file with a clear error when it cannot be written.
#pragma once

#include <filesystem>
#include <string>

namespace cobot {

// The opening of a document `width` x `height` pixels on a white background, sans-serif text;
// `attributes` (e.g. `font-size="12"`) go on the <svg> element. Close it with "</svg>\n".
std::string svgStart(double width, double height, const std::string& attributes = {});

// `text` with &, <, >, " and ' replaced by their XML entities.
std::string svgEscape(const std::string& text);

// Writes `document` to `path`; throws std::runtime_error naming the path when it cannot.
void writeSvgFile(const std::filesystem::path& path, const std::string& document);

}  // namespace cobot
