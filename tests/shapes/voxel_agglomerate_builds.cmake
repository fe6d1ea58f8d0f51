# shapes.voxel_agglomerate_builds (see tests/shapes.cmake): -DIBOND, -DSOURCE (repository), -DOUT (scratch dir).
include(${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake)
file(REMOVE_RECURSE "${OUT}")
run_checked("build-agglomerate --voxels" "${IBOND}" build-agglomerate
            --voxels "${SOURCE}/cases/shapes/lumpy_agglomerate.raw" --dims 40,40,40 --voxel-size 3e-6 --threshold 128
            --primary-radius 8e-6 --porosity 0.52 --seed 3 --out "${OUT}/agg")
foreach(f particles.csv bonds.csv report.json)
  if(NOT EXISTS "${OUT}/agg/${f}")
    message(FATAL_ERROR "${f} was not written")
  endif()
endforeach()
report_number(porosity "${OUT}/agg/report.json" porosity)
report_number(sphericity "${OUT}/agg/report.json" shape sphericity)
if(porosity LESS 0.51 OR porosity GREATER 0.57 OR sphericity LESS 0.7 OR sphericity GREATER 1.1)
  message(FATAL_ERROR "implausible report: porosity ${porosity}, sphericity ${sphericity}")
endif()
