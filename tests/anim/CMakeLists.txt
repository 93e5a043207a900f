# anim_tests (tests/CMakeLists.txt): html_test.cpp reads the viewer's JSON back with report's reader.
target_link_libraries(anim_tests PRIVATE blocksim_report)

# The viewer page in headless Chromium (viewer_check.sh): the two pages anim_viewer_page writes
# (a top view and a perspective view, only one marker moving), played, probed and compared at
# two slider positions. Skipped (exit 77) without chromium, libjs-three or python3-pil.
add_executable(anim_viewer_page viewer_page/viewer_page.cpp)
target_link_libraries(anim_viewer_page PRIVATE blocksim_anim blocksim_engine blocksim_warnings)
add_test(NAME anim.viewer_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_check.sh $<TARGET_FILE:anim_viewer_page>
                 ${CMAKE_BINARY_DIR}/anim_viewer_test)
set_tests_properties(anim.viewer_chromium PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS anim)
