# Sourced by the scripts that run the point kernels (ci-gate.sh, reference-reports.sh,
# scaling.sh): every point kernel but quat_fast_precise, whose only question (does the driver
# rewrite quat_fast's arithmetic?) tests/test_kernels_gpu.cpp answers. The lecture catalogue has
# its own reports (lecture-reports.sh) and is checked by ctest, not gated.
point_kernels="copy,mat3,quat_sandwich,quat_fast,axis_angle,copy2,mat2,complex"
