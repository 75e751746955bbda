// Hot loops compiled twice, for the baseline x86-64 and for AVX2, the processor picking one when
// the program loads (GCC's function multiversioning, `target_clones`): twice the lanes where the
// machine has them, and Debian's baseline where it does not. The clones keep their sums in the
// source's order (AVX2 alone enables no FMA contraction), so results are the same bits either way
// (the denoiser's image, checked against the baseline build). Elsewhere (clang, other
// processors) one version, as before.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PIVOL_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PIVOL_VECTOR_CLONES
#endif
