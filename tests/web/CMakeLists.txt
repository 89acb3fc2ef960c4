# The website: its pure cores, its API against real processes (cobot-server + cobot-web), and
# the pages in headless Chromium (Selenium) against a whole simulated fleet.
cobot_test(web_core_test SRCS web_core_test.cc DEPS cobot_web_core LABELS web)
cobot_test(web_api_test SRCS web_api_test.cc DEPS cobot_common PkgConfig::HTTPLIB nlohmann_json::nlohmann_json TIMEOUT 240 LABELS web)
add_dependencies(web_api_test cobot-server cobot-web)

# The pages in headless Chromium (Debian's chromium, chromium-driver, python3-selenium) against
# server + simulator + robots + web; screenshots and measurements in build/test-output/web.
get_property(web_browser_domain GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN)
math(EXPR next_domain "${web_browser_domain} + 1")
set_property(GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN ${next_domain})
add_test(NAME web_browser_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py)
set_tests_properties(web_browser_test PROPERTIES
  ENVIRONMENT "COBOT_DOMAIN=${web_browser_domain};COBOT_BIN_DIR=${PROJECT_BINARY_DIR}/bin;COBOT_WEB_SCREENSHOTS=${PROJECT_BINARY_DIR}/test-output/web"
  TIMEOUT 300 LABELS web)

# The live map with 50 robots (statuses from web-status-flood) in headless Chromium: >= 5 drawn
# updates a second; measurements in build/test-output/web/map50.json.
add_executable(web-status-flood status_flood_main.cc)
target_link_libraries(web-status-flood PRIVATE cobot_warnings cobot_dds CLI11::CLI11)
set_target_properties(web-status-flood PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
get_property(web_map_domain GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN)
math(EXPR next_domain "${web_map_domain} + 1")
set_property(GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN ${next_domain})
add_test(NAME web_map_load_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/map_load_test.py)
set_tests_properties(web_map_load_test PROPERTIES
  ENVIRONMENT "COBOT_DOMAIN=${web_map_domain};COBOT_BIN_DIR=${PROJECT_BINARY_DIR}/bin;COBOT_WEB_SCREENSHOTS=${PROJECT_BINARY_DIR}/test-output/web"
  TIMEOUT 180 LABELS web)
