# engine: worlds, humans, the trial loop, scenes, batches, pictures. Each
# folder is one library; heavy libraries are PRIVATE to the one that uses them.
add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(maps)
add_subdirectory(humans)
add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(batch)
add_subdirectory(pictures)
add_subdirectory(render)
