// Shared wording of the kernels' error bounds: why a derived bound may stand more than twice above
// the worst case the search finds (bench/search/worst_case.cpp), for the kernels whose
// error_bound_gap gives that reason.
#pragma once

// A first-order bound (Higham, Accuracy and Stability, 3.1) takes every rounding at its largest,
// u of its result, and adds them with one sign.
#define ROTBENCH_FIRST_ORDER_GAP                                                              \
  "a first-order bound takes every rounding at its largest, u of its result, and adds them "  \
  "with one sign; a rounding reaches u only for a result halfway between two floats, and no " \
  "input the search found puts them all there with one sign"

// A matrix times a vector, bounded by u || |R| ||_2 |v| per rounding: || |R| ||_2 = sqrt 3 needs
// every |R_ij| = 1/sqrt 3, a Hadamard matrix of order 3, which does not exist.
#define ROTBENCH_MATRIX_GAP                                                                      \
  "the sqrt 3 of || |R| ||_2 needs every |R_ij| = 1/sqrt 3, which no rotation has (there is no " \
  "Hadamard matrix of order 3), and " ROTBENCH_FIRST_ORDER_GAP
