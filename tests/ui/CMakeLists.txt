# GUI tests: offscreen (set on the test by the GUI flag), temporary settings, label ui.
ehss_add_test(NAME tst_ui_mainwindow SOURCES tst_mainwindow.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
ehss_add_test(NAME tst_ui_decimate SOURCES tst_decimate.cpp LIBS ehss_ui LABELS ui GUI)
ehss_add_test(NAME tst_ui_setupfile SOURCES tst_setupfile.cpp LIBS ehss_ui LABELS ui GUI)
ehss_add_test(NAME tst_ui_screenshot SOURCES tst_screenshot.cpp LIBS Qt6::Gui LABELS ui GUI TIMEOUT 120)
target_compile_definitions(tst_ui_screenshot PRIVATE EHSS_LAB_EXE="$<TARGET_FILE:ehss-lab>")
add_dependencies(tst_ui_screenshot ehss-lab)
ehss_add_test(NAME tst_ui_help SOURCES tst_help.cpp LIBS ehss_ui LABELS ui GUI)
# Operator-grade GUI: runs as records of their own, and the operator's details.
ehss_add_test(NAME tst_ui_runs SOURCES tst_runs.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
ehss_add_test(NAME tst_ui_operator SOURCES tst_operator.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
