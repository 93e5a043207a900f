# The conformance report. report.facts runs `blocksim report` on the real report file
# (diagrams/report.json: the facts files diagrams/cobot/facts_ch*.json, diagrams/arm/facts_ch2.json
# and every experiment beside them): it fails when any fact fails or any experiment fails, so
# every SPEC number there is checked here and nowhere else.
# report.chromium then renders the page it wrote in headless Chromium (chromium_check.sh), and
# report.animations checks its animation viewers against the experiments' <animation>
# declarations and the runs' CSVs (animations_check.py).
add_test(NAME report.facts
         COMMAND blocksim report --out ${CMAKE_BINARY_DIR}/report_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report.facts PROPERTIES FIXTURES_SETUP report_page TIMEOUT 1200 LABELS report)
add_test(NAME report.chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/chromium_check.sh ${CMAKE_BINARY_DIR}/report_test)
set_tests_properties(report.chromium PROPERTIES FIXTURES_REQUIRED report_page TIMEOUT 900 LABELS report)
add_test(NAME report.animations
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/animations_check.py ${CMAKE_BINARY_DIR}/report_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report.animations PROPERTIES FIXTURES_REQUIRED report_page TIMEOUT 120 LABELS report)

# The control analyses of the report (report/analysis.h): closed forms against the linearized
# diagrams, and the page sections they make.
blocksim_test(report_tests ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_link_libraries(report_tests PRIVATE blocksim_report blocksim_plot blocksim::blocksim)
# report.analysis: `blocksim report` on a facts file with Fig 7.5 alone (no experiment to run):
# the page has both analysis sections after it, passed, with their figures.
add_test(NAME report.analysis
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analysis_check.sh $<TARGET_FILE:blocksim>
                 ${CMAKE_BINARY_DIR}/report_analysis_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report.analysis PROPERTIES TIMEOUT 600 LABELS report)
