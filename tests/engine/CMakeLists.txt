# The engine's tests, in one binary; each folder lists its own sources.
evacsim_test_binary(engine_tests unit)
target_link_libraries(engine_tests PRIVATE
  evacsim_analysis evacsim_batch evacsim_scene evacsim_sim evacsim_maps evacsim_perception_eval evacsim_perception evacsim_pictures evacsim_recording evacsim_render evacsim_render_core
  evacsim_world evacsim_humans evacsim_common evacsim_guidance
  opencv_core opencv_imgcodecs opencv_videoio)  # tests that write and read back images and video
add_subdirectory(analysis)
add_subdirectory(batch)
add_subdirectory(common)
add_subdirectory(humans)
add_subdirectory(maps)
add_subdirectory(perception)
add_subdirectory(pictures)
add_subdirectory(recording)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(sim)
add_subdirectory(world)

# Unit tests but for the trials (the guided closed loop, and the hand-off walk
# on a map), the sweeps of trials, and whole scenes on maps made into trial
# setups. Slow: over 5 s in a -j1 run on the quiet machine, and again alone
# (maze trial 15.5 s, the three scenes 7.6 s, simple trial 7.0 s, depot scene
# 5.8 s; the depot trial takes 3.9 s).
evacsim_test_labels(engine_tests
  INTEGRATION
    Trial.GuidesThePersonAcrossTheOpenAreaToTheExit
    Trial.GuidesTheHumanItIsGiven
    Trial.APersonWhoNeverMovesEndsTheTrialAsStalledAfterStallTime
    Trial.AWalkingPersonIsNeverStalledEvenWithAShortStallTime
    Trial.TheViewpointLiesAlongTheWayAheadWhileThePersonFacesBack
    TrialOnMap*.*
    TrialTracking.*
    TrialContext.*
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
    RenderSight.AClosedLoopCampusRunWithTheVisionPersonReachesTheExit
    DoorDeadlock.*
    TableI/DeadlockRegression.*
  SLOW
    TableI/DeadlockRegression.*
    RenderSight.AClosedLoopCampusRunWithTheVisionPersonReachesTheExit
    RenderDetector.OnGeneratedCampusViewsFindsTheUavWhereItShowsAndNothingElse
    TrialOnMap.MazeSceneGuidedRunReachesTheExitWithoutCollision
    TrialOnMap.SimpleSceneGuidedRunReachesTheExitWithoutCollision
    SceneMapWorldSharedData.DepotSceneRoutesOverTheOfflineMapWithContext
    WorldScenes.ScenesLoadAndRoute)
