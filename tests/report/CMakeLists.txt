# Output and report tests: the VTK writer, force chains, lab data, the seed band, the report's
# figures and page.
# Tests that need a tool outside the build (gnuplot, python3 with VTK, chromium) are registered
# only when configure finds it; `make test` installs them first (tools/bootstrap --with-report),
# so on CI they always run. Configure prints which ones are off.

add_library(dssdem_test_fixtures STATIC sim_fixture.cpp run_fixture.cpp)
target_link_libraries(dssdem_test_fixtures PUBLIC dssdem_cli PRIVATE dssdem_warnings)
target_include_directories(dssdem_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

dssdem_test(test_vtk_writer test_vtk_writer.cpp)
dssdem_test(test_lab_data test_lab_data.cpp)
dssdem_test(test_report_force_chains test_report_force_chains.cpp)
dssdem_test(test_report_run_data test_report_run_data.cpp)
dssdem_test(test_seed_band test_seed_band.cpp)
foreach(t test_vtk_writer test_lab_data test_report_force_chains test_report_run_data)
  target_link_libraries(${t} PRIVATE dssdem_test_fixtures)
endforeach()

# Helpers the script-driven checks call: they write a VTK snapshot with its expected values, and
# synthetic results folders. Always built, so that a later configure can register the checks.
add_executable(vtk_fixture_writer vtk_fixture_writer.cpp)
target_link_libraries(vtk_fixture_writer PRIVATE dssdem_test_fixtures dssdem_warnings)
add_executable(report_fixture_writer report_fixture_writer.cpp)
target_link_libraries(report_fixture_writer PRIVATE dssdem_test_fixtures dssdem_warnings)

set(report_work ${CMAKE_CURRENT_BINARY_DIR}/work)

find_program(DSSDEM_GNUPLOT gnuplot)
if(DSSDEM_GNUPLOT)
  # Built always; discovered only with gnuplot, since every case draws figures.
  add_executable(test_report_figures test_report_figures.cpp)
  target_link_libraries(test_report_figures PRIVATE dssdem_test_fixtures dssdem_cli GTest::gtest_main dssdem_warnings)
  target_compile_definitions(test_report_figures PRIVATE
    DSSDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DSSDEM_BINARY="$<TARGET_FILE:dssdem>")
  add_dependencies(test_report_figures dssdem)
  gtest_discover_tests(test_report_figures PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" LABELS report
    DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "dssdem: gnuplot not found: the report figure tests are off (tools/bootstrap installs it)")
endif()

# VTK's Python bindings: Debian's python3-vtk9 installs them for /usr/bin/python3, which need not
# be the first python3 on PATH, so each candidate is asked whether it can import them.
set(DSSDEM_VTK_PYTHON "")
foreach(candidate /usr/bin/python3 python3)
  find_program(_python_candidate ${candidate} NO_CACHE)
  if(_python_candidate AND NOT DSSDEM_VTK_PYTHON)
    execute_process(COMMAND ${_python_candidate} -c "import vtkmodules.vtkIOXML, vtkmodules.vtkCommonCore"
                    RESULT_VARIABLE _vtk_rc OUTPUT_QUIET ERROR_QUIET)
    if(_vtk_rc EQUAL 0)
      set(DSSDEM_VTK_PYTHON ${_python_candidate})
    endif()
  endif()
  unset(_python_candidate)
endforeach()
if(DSSDEM_VTK_PYTHON)
  add_test(NAME vtk_roundtrip_python_vtk
           COMMAND ${DSSDEM_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py
                   $<TARGET_FILE:vtk_fixture_writer> ${report_work}/vtk)
  set_tests_properties(vtk_roundtrip_python_vtk PROPERTIES TIMEOUT 120 LABELS report)
else()
  message(STATUS "dssdem: python3 with VTK not found: the VTK round-trip test is off "
                 "(tools/bootstrap --with-report installs python3-vtk9)")
endif()

find_program(DSSDEM_CHROMIUM NAMES chromium chromium-browser)
find_program(DSSDEM_PYTHON3 NAMES python3)
if(DSSDEM_CHROMIUM AND DSSDEM_PYTHON3 AND DSSDEM_GNUPLOT)
  add_test(NAME report_page_checker_self_test
           COMMAND ${DSSDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_report_page.py
                   --chromium ${DSSDEM_CHROMIUM} --self-test ${report_work}/page_self_test)
  add_test(NAME report_page_in_chromium
           COMMAND ${DSSDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_report_page.py
                   --chromium ${DSSDEM_CHROMIUM}
                   --report $<TARGET_FILE:dssdem> $<TARGET_FILE:report_fixture_writer>
                            ${PROJECT_SOURCE_DIR}/cases/lab/GLS-2mm-100-D-M.csv ${report_work}/page)
  set_tests_properties(report_page_checker_self_test report_page_in_chromium PROPERTIES TIMEOUT 120
    LABELS report)
else()
  message(STATUS "dssdem: chromium (or python3, gnuplot) not found: the report page check is off "
                 "(tools/bootstrap --with-report installs chromium)")
endif()
