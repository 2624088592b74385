# engine: worlds, humans, the trial loop, scenes, batches, pictures,
# rendering and recording. Each folder is one library (render two: with and
# without GL); heavy libraries are PRIVATE to the one that uses them.
add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(maps)
add_subdirectory(perception)
add_subdirectory(humans)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(batch)
add_subdirectory(pictures)
add_subdirectory(recording)
add_subdirectory(analysis)
