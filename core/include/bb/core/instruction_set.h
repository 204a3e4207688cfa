// The instruction set this build was compiled for (the BB_ARCH option, cmake/BbArch.cmake), and
// the check that refuses to run it on a CPU that lacks the extensions the code may use.
#pragma once

#include <cstdio>
#include <span>
#include <string_view>

namespace bb {

// What was asked and what it means: "native (x86-64-v4: avx512f avx2 fma)", "x86-64-v3
// (x86-64-v3: avx2 fma)", "portable (x86-64 baseline, SSE2)". Recorded with every result.
std::string_view InstructionSet();

// The CPU extensions the compiled code may use ("sse3", ..., "avx2", "fma", ...), found at
// configure time from the macros the compiler defines with the flag; empty for a portable build.
std::span<const char* const> BuildCpuFeatures();

// Whether this CPU (and its operating system, for the AVX state) supports `feature`, a name of
// BuildCpuFeatures(); false for a name it does not know.
bool CpuHasFeature(const char* feature);

// Writes one line "PROGRAM: error: ..." naming what this CPU lacks of `features` (a null-terminated
// list) to `out` and returns false; returns true, writing nothing, when it has them all.
//
// Every program of the project runs this for BuildCpuFeatures() before any static initializer
// (a constructor in instruction_set.cc, linked into every executable through bb::core) and exits
// with status 2 when it fails: a binary built with -march=native run on an older CPU stops with
// that line instead of an illegal instruction deep in a kernel. The file is compiled for the
// architecture's baseline so that the check itself can run anywhere.
bool CheckCpuFeatures(const char* program, const char* const* features, std::FILE* out);

}  // namespace bb
