# GUI tests: offscreen (set on the test by the GUI flag), temporary settings, label ui.
ehss_add_test(NAME tst_ui_mainwindow SOURCES tst_mainwindow.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
ehss_add_test(NAME tst_ui_decimate SOURCES tst_decimate.cpp LIBS ehss_ui LABELS ui GUI)
ehss_add_test(NAME tst_ui_screenshot SOURCES tst_screenshot.cpp LIBS Qt6::Gui LABELS ui GUI TIMEOUT 120)
target_compile_definitions(tst_ui_screenshot PRIVATE EHSS_LAB_EXE="$<TARGET_FILE:ehss-lab>")
add_dependencies(tst_ui_screenshot ehss-lab)
ehss_add_test(NAME tst_ui_help SOURCES tst_help.cpp LIBS ehss_ui LABELS ui GUI)
ehss_add_test(NAME tst_ui_charts SOURCES tst_charts.cpp LIBS ehss_ui LABELS ui GUI TIMEOUT 120)
ehss_add_test(NAME tst_ui_charts_explorer SOURCES tst_charts_explorer.cpp LIBS ehss_ui LABELS ui GUI TIMEOUT 180)
# German: Qt's own translation, the help pages in German and their fallback to English
# (i18n/english-only.md is a page that only the test embeds).
ehss_add_test(NAME tst_ui_i18n SOURCES tst_i18n.cpp LIBS ehss_ui LABELS ui GUI)
qt_add_resources(tst_ui_i18n tst_i18n_pages PREFIX /help BASE i18n FILES i18n/english-only.md)
# Operator-grade GUI: runs as records of their own, and the operator's details.
ehss_add_test(NAME tst_ui_runs SOURCES tst_runs.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
ehss_add_test(NAME tst_ui_operator SOURCES tst_operator.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
# The GUI tells the truth: what is in force vs what the setup shows, runs told apart by what differs.
ehss_add_test(NAME tst_ui_setup SOURCES tst_setup.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 300)
# Run > Calibrate…: the fit on its worker thread, cancel, results, overlay, apply (issue 11).
ehss_add_test(NAME tst_ui_calibrate SOURCES tst_calibrate.cpp WindowFixture.h LIBS ehss_ui LABELS ui GUI TIMEOUT 600)
# The shadow twin in the GUI: the Twin box, the residual chart, an alarm from ehss-virtual-rig's
# plant fault over Modbus (label rig, like tst_ui_rig: a real-time child process).
ehss_add_test(NAME tst_ui_twin SOURCES tst_twin.cpp ../rig/RigTestSupport.h
              LIBS ehss_ui PkgConfig::MODBUS LABELS rig GUI TIMEOUT 180)
add_dependencies(tst_ui_twin ehss-virtual-rig)
set_tests_properties(tst_ui_twin PROPERTIES RUN_SERIAL TRUE)
