# The conformance report. report.facts runs `blocksim report` on the real report file
# (diagrams/report.json: the facts files diagrams/cobot/facts_ch*.json, diagrams/arm/facts_ch2.json
# and every experiment beside them): it fails when any fact fails or any experiment fails, so
# every SPEC number there is checked here and nowhere else.
# report.chromium then renders the page it wrote in headless Chromium (chromium_check.sh).
add_test(NAME report.facts
         COMMAND blocksim report --out ${CMAKE_BINARY_DIR}/report_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report.facts PROPERTIES FIXTURES_SETUP report_page TIMEOUT 1200 LABELS report)
add_test(NAME report.chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/chromium_check.sh ${CMAKE_BINARY_DIR}/report_test)
set_tests_properties(report.chromium PROPERTIES FIXTURES_REQUIRED report_page TIMEOUT 600 LABELS report)
