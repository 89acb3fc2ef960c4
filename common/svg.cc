#include "common/svg.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cobot {

std::string svgStart(double width, double height, const std::string& attributes) {
  std::ostringstream o;
  o.precision(2);
  o << std::fixed << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << ' ' << height << "\" font-family=\"sans-serif\""
    << (attributes.empty() ? "" : " " + attributes) << ">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  return o.str();
}

std::string svgEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

void writeSvgFile(const std::filesystem::path& path, const std::string& document) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write SVG to " + path.string());
  out << document;
  if (!out.flush()) throw std::runtime_error("cannot write SVG to " + path.string());
}

}  // namespace cobot
