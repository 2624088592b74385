# The engine's tests, in one binary; each folder lists its own sources.
evacsim_test_binary(engine_tests unit)
target_link_libraries(engine_tests PRIVATE
  evacsim_batch evacsim_scene evacsim_sim evacsim_maps evacsim_pictures evacsim_world
  evacsim_humans evacsim_common evacsim_guidance
  opencv_core opencv_imgcodecs opencv_videoio)  # tests that write and read back images and video
add_subdirectory(batch)
add_subdirectory(common)
add_subdirectory(humans)
add_subdirectory(maps)
add_subdirectory(pictures)
add_subdirectory(scene)
add_subdirectory(sim)
add_subdirectory(world)

# Unit tests but for the trials (the guided closed loop, and the hand-off walk
# on a map), the sweeps of trials, and whole scenes on maps made into trial
# setups. Slow: the least of three -j1 runs over 5 s (maze trial 20.7 s,
# simple trial 10.9 s, depot scene 9.2 s, the three scenes 8.5 s, depot trial
# 6.0 s).
evacsim_test_labels(engine_tests
  INTEGRATION
    Trial.GuidesThePersonAcrossTheOpenAreaToTheExit
    Trial.GuidesTheHumanItIsGiven
    Trial.APersonWhoNeverMovesEndsTheTrialAsStalledAfterStallTime
    Trial.AWalkingPersonIsNeverStalledEvenWithAShortStallTime
    Trial.TheViewpointLiesAlongTheWayAheadWhileThePersonFacesBack
    TrialOnMap*.*
    TrialSightReach.FacingAWallOneAndAHalfMetresAheadTheReachIsOneMetre
    TrialSightReach.TheReachIsTheClearSightLessTheMarginUpToRAndNeverBelowZero
    TrialSightReach.InOpenSpaceTheReachIsR
    Evaluation.AFailingPrimaryFallsBackOnIpoptAndIsCounted
    Evaluation.IpoptAloneHasNoSolverFallbacks
    Evaluation.TheScenesStructuredSolverGuidesTheTrialDeterministically
    Handoff.StaysInFreeSpaceOnAMap
    RunSweep.OneProcessTwoWorkersAndThreeShardsGiveTheSameRows
    RunSweep.TrialsNumberOnAcrossScenesAndShardsCanBeEmpty
    RunSweep.EveryRowHasItsScenesSolverAndTheStructuredOneIsTheSameOnTwoWorkers
    WorldScenes.ScenesLoadAndRoute
    SceneMapWorldSharedData.DepotSceneRoutesOverTheOfflineMapWithContext
  SLOW
    TrialOnMap.MazeSceneGuidedRunReachesTheExitWithoutCollision
    TrialOnMap.SimpleSceneGuidedRunReachesTheExitWithoutCollision
    TrialOnMapSharedData.DepotGuidedRunReachesTheExitWithoutCollision
    SceneMapWorldSharedData.DepotSceneRoutesOverTheOfflineMapWithContext
    WorldScenes.ScenesLoadAndRoute)
