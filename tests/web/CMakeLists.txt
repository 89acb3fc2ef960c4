# The website: its pure cores, its API against real processes (cobot-server + cobot-web), and
# the pages in headless Chromium (Selenium) against a whole simulated fleet.
cobot_test(web_core_test SRCS web_core_test.cc DEPS cobot_web_core LABELS web)
cobot_test(web_api_test SRCS web_api_test.cc DEPS cobot_common PkgConfig::HTTPLIB nlohmann_json::nlohmann_json TIMEOUT 240 LABELS web)
add_dependencies(web_api_test cobot-server cobot-web)
