# End-to-end tests of `ibond build-agglomerate` through the binary (tests/shapes/*.cmake):
#   shapes.stl_agglomerate_runs     the shipped STL example -> particles.csv, bonds.csv, report.json, built twice
#                                   with one seed (identical files), then a short `ibond run` of a case reading them
#   shapes.voxel_agglomerate_builds the shipped voxel example -> the three files with a plausible report
add_test(NAME shapes.stl_agglomerate_runs
         COMMAND ${CMAKE_COMMAND} -DIBOND=$<TARGET_FILE:ibond> -DSOURCE=${CMAKE_SOURCE_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shapes_out/stl -P ${CMAKE_CURRENT_SOURCE_DIR}/shapes/stl_agglomerate_runs.cmake)
add_test(NAME shapes.voxel_agglomerate_builds
         COMMAND ${CMAKE_COMMAND} -DIBOND=$<TARGET_FILE:ibond> -DSOURCE=${CMAKE_SOURCE_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shapes_out/voxels -P ${CMAKE_CURRENT_SOURCE_DIR}/shapes/voxel_agglomerate_builds.cmake)
set_tests_properties(shapes.stl_agglomerate_runs shapes.voxel_agglomerate_builds PROPERTIES LABELS shapes)
