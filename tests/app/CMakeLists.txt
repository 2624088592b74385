# The CLI tests run the real evacsim binary (EVACSIM_BINARY).
evacsim_test_binary(app_tests integration
  analyze_cli_test.cc
  cli_test.cc
  map_cli_test.cc
  mesh_cli_test.cc
  person_cli_test.cc
  play_cli_test.cc
  render_cli_test.cc
  slurm_sweep_test.cc
  trials_cli_test.cc)
add_dependencies(app_tests evacsim)
target_link_libraries(app_tests PRIVATE
  evacsim_batch evacsim_scene evacsim_sim evacsim_maps evacsim_pictures evacsim_world
  evacsim_common evacsim_guidance opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)

# All integration: each runs the CLI. Slow: over 5 s in a -j1 run on the
# quiet machine (bench mpc --compare: 15.0 s; the Slurm sweep, its daemons
# started and stopped: 12 s, the cancelled merge 7.6 s). The Slurm* suites are
# labelled slurm too (tests/CMakeLists.txt).
evacsim_test_labels(app_tests
  SLOW
    Cli.BenchMpcCompareReplaysTheLoopWithBothSolvers
    MeshCli.RunGuidesThePersonAcrossTheCampusAtMediumMessiness
    MeshCli.BenchWorldPrintsItsFiguresAsJson
    MeshCli.MapDrawsTheFlattenedCampusAndHighMessinessClosesTwoPathways
    MeshCli.TrialsAtTwoLevelsFillThePapersTableII
    RenderCli.FramesPerViewAndAVideoOfThem
    RenderPlayCli.AScriptedSessionRecordsKeysWhoseReplayWalksTheSameTrajectory
    SlurmSweep.*)
