// Internal: function multiversioning for the vectorized loops.
//
// A function marked WRINKLE_CLONES is compiled three times — AVX-512 (x86-64-v4), AVX2+FMA
// (x86-64-v3) and baseline x86-64 — and the dynamic loader picks the widest one the CPU
// supports (GCC target_clones, an ifunc). The build stays portable; -ffp-contract=off keeps
// the three versions' arithmetic identical.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WRINKLE_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define WRINKLE_CLONES
#endif
