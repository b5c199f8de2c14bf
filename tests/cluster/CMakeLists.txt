# Cluster tests (label cluster): a single-node Slurm started by the test itself (munged,
# slurmctld, slurmd as root on a generated slurm.conf, 127.0.0.1 only) running the scripts of
# packaging/slurm end to end. Serial: it runs sweeps on every core of the machine.
ehss_add_test(NAME tst_slurm_study SOURCES tst_slurm_study.cpp SlurmCluster.h
              LIBS nlohmann_json::nlohmann_json LABELS cluster TIMEOUT 180)
target_compile_definitions(tst_slurm_study PRIVATE EHSS_CLI_PATH="$<TARGET_FILE:ehss-cli>"
                           EHSS_SLURM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/packaging/slurm")
add_dependencies(tst_slurm_study ehss-cli)
set_tests_properties(tst_slurm_study PROPERTIES RUN_SERIAL TRUE)
