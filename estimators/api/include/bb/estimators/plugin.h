// The entry point of a beliefbench plugin: a shared library that `beliefbench --plugin LIB.so`
// loads (dlopen) before the command runs, and whose estimators (and policies) then serve every
// command like the built-ins. A plugin writes one line,
//
//   BB_PLUGIN_ENTRY_POINT(RegisterMine)   // void RegisterMine(bb::PluginContext& context)
//
// which defines the two extern "C" functions the host looks up (dlsym):
//
//   const BbPluginAbi* bb_plugin_abi_descriptor(void)   what the plugin was built against
//   int bb_plugin_register(const BbPluginHost* host)    adds the plugin's entries to the host's
//                                                         registries; 0 on success
//
// The host compares the descriptor with its own before it calls anything that touches a C++
// object, and refuses a plugin built against another beliefbench version or toolchain: the plugin
// writes into the host's Registry objects with its own copy of the registry code, which is sound
// only while both sides agree on the layout of every type involved (Registry, EstimatorInfo,
// std::function, Eigen's matrices). bb_plugin_register checks the host's descriptor again, so a
// host that skipped the comparison is refused too. docs/plugins.md explains the whole protocol.
#pragma once

#include <Eigen/Core>  // EIGEN_*_VERSION, EIGEN_MAX_ALIGN_BYTES: part of the ABI
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <version>  // the standard library's version macros

#include "bb/estimators/plugin_version.h"  // BB_PLUGIN_BELIEFBENCH_VERSION, from project(VERSION)

namespace bb {
class Registry;
class PolicyRegistry;
}  // namespace bb

extern "C" {

// What a binary was built against. Plain C, and only ever extended at the end, so that a host can
// read the descriptor of a plugin from any beliefbench version and name both versions when they
// differ.
struct BbPluginAbi {
  const char* beliefbench_version;  // "0.1.0": the project's VERSION in CMake
  const char* toolchain;            // BB_PLUGIN_TOOLCHAIN below
};

// What the host hands bb_plugin_register. On failure the entry point writes a one-line reason,
// NUL-terminated, into error[0 .. error_size).
struct BbPluginHost {
  const BbPluginAbi* abi;  // the host's
  bb::Registry* estimators;
  bb::PolicyRegistry* policies;
  char* error;
  std::size_t error_size;
};

}  // extern "C"

#define BB_PLUGIN_STRINGIFY_(x) #x
#define BB_PLUGIN_STRINGIFY(x) BB_PLUGIN_STRINGIFY_(x)

#if defined(__clang__)
#define BB_PLUGIN_COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define BB_PLUGIN_COMPILER "GCC " __VERSION__
#else
#define BB_PLUGIN_COMPILER "unknown compiler"
#endif

#if defined(_LIBCPP_VERSION)
#define BB_PLUGIN_STDLIB "libc++ " BB_PLUGIN_STRINGIFY(_LIBCPP_VERSION)
#elif defined(__GLIBCXX__)
#define BB_PLUGIN_STDLIB                                                           \
  "libstdc++ " BB_PLUGIN_STRINGIFY(__GLIBCXX__) " cxx11-abi " BB_PLUGIN_STRINGIFY( \
      _GLIBCXX_USE_CXX11_ABI)
#else
#define BB_PLUGIN_STDLIB "unknown standard library"
#endif

// The vector extensions decide Eigen's packet size and its allocation alignment: memory one side
// allocates the other frees, so they must agree.
#if defined(__AVX512F__)
#define BB_PLUGIN_ISA_AVX512 " avx512f"
#else
#define BB_PLUGIN_ISA_AVX512 ""
#endif
#if defined(__AVX2__)
#define BB_PLUGIN_ISA_AVX2 " avx2"
#elif defined(__AVX__)
#define BB_PLUGIN_ISA_AVX2 " avx"
#else
#define BB_PLUGIN_ISA_AVX2 ""
#endif
#if defined(__FMA__)
#define BB_PLUGIN_ISA_FMA " fma"
#else
#define BB_PLUGIN_ISA_FMA ""
#endif

// An instrumented plugin in a plain host (or the reverse) fails in dlopen at best.
#if defined(__SANITIZE_ADDRESS__)
#define BB_PLUGIN_SANITIZER ", asan"
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BB_PLUGIN_SANITIZER ", asan"
#endif
#endif
#ifndef BB_PLUGIN_SANITIZER
#define BB_PLUGIN_SANITIZER ""
#endif

// One string literal, expanded where it is used: in the plugin's own translation unit by
// BB_PLUGIN_ENTRY_POINT, in the host's by its loader, so each side describes its own build.
// "GCC 12.2.0, libstdc++ 20220819 cxx11-abi 1, C++ 202002L, Eigen 3.4.0 (align 64: avx512f avx2
// fma)".
#define BB_PLUGIN_TOOLCHAIN \
  BB_PLUGIN_COMPILER ", " BB_PLUGIN_STDLIB ", C++ " BB_PLUGIN_STRINGIFY(__cplusplus) ", Eigen " \
      BB_PLUGIN_STRINGIFY(EIGEN_WORLD_VERSION) "." BB_PLUGIN_STRINGIFY(EIGEN_MAJOR_VERSION) "."  \
      BB_PLUGIN_STRINGIFY(EIGEN_MINOR_VERSION) " (align " BB_PLUGIN_STRINGIFY(                  \
          EIGEN_MAX_ALIGN_BYTES) ":" BB_PLUGIN_ISA_AVX512 BB_PLUGIN_ISA_AVX2 BB_PLUGIN_ISA_FMA  \
          ")" BB_PLUGIN_SANITIZER

namespace bb {

// What a plugin's register function receives: the host's registries. Estimators added here serve
// every command; a factory may also create a built-in by name through `estimators` (keep the
// reference: the registry outlives every estimator made from it).
struct PluginContext {
  Registry& estimators;
  PolicyRegistry& policies;
};

namespace plugin_detail {

inline bool SameAbi(const BbPluginAbi& a, const BbPluginAbi& b) {
  return std::strcmp(a.beliefbench_version, b.beliefbench_version) == 0 &&
         std::strcmp(a.toolchain, b.toolchain) == 0;
}

// Copies `text` into the host's error buffer, truncated, NUL-terminated.
inline void WriteError(const BbPluginHost& host, const char* text) {
  if (host.error == nullptr || host.error_size == 0) return;
  std::size_t n = std::strlen(text);
  if (n >= host.error_size) n = host.error_size - 1;
  std::memcpy(host.error, text, n);
  host.error[n] = '\0';
}

// The body of bb_plugin_register: no exception may cross the C boundary.
template <typename RegisterFunction>
int Register(const BbPluginHost* host, const BbPluginAbi& built_against,
             RegisterFunction&& register_function) noexcept {
  if (host == nullptr) return 1;
  if (host->abi == nullptr || !SameAbi(*host->abi, built_against)) {
    WriteError(*host, "the host's beliefbench version or toolchain differs from the plugin's");
    return 1;
  }
  if (host->estimators == nullptr || host->policies == nullptr) {
    WriteError(*host, "the host passed no registries");
    return 1;
  }
  try {
    PluginContext context{*host->estimators, *host->policies};
    register_function(context);
    return 0;
  } catch (const std::exception& e) {
    WriteError(*host, e.what());
  } catch (...) {
    WriteError(*host, "unknown exception");
  }
  return 1;
}

}  // namespace plugin_detail
}  // namespace bb

#define BB_PLUGIN_ABI_SYMBOL "bb_plugin_abi_descriptor"
#define BB_PLUGIN_REGISTER_SYMBOL "bb_plugin_register"

// Defines the plugin's two entry points around `register_function`, a function (or a lambda
// without captures) taking bb::PluginContext&. Use it once per shared library, at namespace scope.
#define BB_PLUGIN_ENTRY_POINT(register_function)                                                   \
  extern "C" __attribute__((visibility("default"))) const BbPluginAbi* bb_plugin_abi_descriptor(   \
      void) {                                                                                      \
    static const BbPluginAbi built_against = {BB_PLUGIN_BELIEFBENCH_VERSION, BB_PLUGIN_TOOLCHAIN}; \
    return &built_against;                                                                         \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) int bb_plugin_register(                        \
      const BbPluginHost* host) {                                                                  \
    return ::bb::plugin_detail::Register(host, *bb_plugin_abi_descriptor(), register_function);    \
  }
