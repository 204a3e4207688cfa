// Compiled for the architecture's baseline (BB_ARCH_BASELINE in core/CMakeLists.txt), whatever
// BB_ARCH asks for: the check runs before anything else and must not itself use an instruction
// the CPU may lack. The start-up path therefore calls only C functions and compiler built-ins, no
// inline C++ library code (the linker may keep another object's copy of an inline function, one
// compiled with the build's flags).
#include "bb/core/instruction_set.h"

#include <cerrno>  // program_invocation_short_name
#include <cstdlib>
#include <cstring>

#include "bb_instruction_set.h"  // generated (cmake/BbArch.cmake)

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#define BB_X86 1
#else
#define BB_X86 0
#endif

namespace bb {
namespace {

constexpr const char* kBuildFeatures[] = {BB_CPU_FEATURE_LIST};

#if BB_X86
// The bit of a CPUID register; for the four names Clang's __builtin_cpu_supports does not know.
bool CpuidBit(unsigned leaf, unsigned subleaf, int reg, unsigned bit) {
  unsigned regs[4] = {0, 0, 0, 0};
  if (__get_cpuid_count(leaf, subleaf, &regs[0], &regs[1], &regs[2], &regs[3]) == 0) return false;
  return (regs[reg] & bit) != 0;
}
constexpr int kEax = 0;
constexpr int kEcx = 2;
#endif

}  // namespace

std::string_view InstructionSet() { return BB_INSTRUCTION_SET; }

std::span<const char* const> BuildCpuFeatures() {
  return {kBuildFeatures, sizeof(kBuildFeatures) / sizeof(kBuildFeatures[0]) - 1};
}

bool CpuHasFeature(const char* feature) {
#if BB_X86
  // __builtin_cpu_supports takes a literal, hence one comparison per name. The AVX and AVX-512
  // names also require the operating system to save the wider registers (libgcc checks XGETBV).
#define BB_SUPPORTS(name) \
  if (std::strcmp(feature, name) == 0) return __builtin_cpu_supports(name) != 0
  BB_SUPPORTS("sse3");
  BB_SUPPORTS("ssse3");
  BB_SUPPORTS("sse4.1");
  BB_SUPPORTS("sse4.2");
  BB_SUPPORTS("popcnt");
  BB_SUPPORTS("avx");
  BB_SUPPORTS("avx2");
  BB_SUPPORTS("fma");
  BB_SUPPORTS("bmi");
  BB_SUPPORTS("bmi2");
  BB_SUPPORTS("avx512f");
  BB_SUPPORTS("avx512cd");
  BB_SUPPORTS("avx512dq");
  BB_SUPPORTS("avx512bw");
  BB_SUPPORTS("avx512vl");
  BB_SUPPORTS("avx512ifma");
  BB_SUPPORTS("avx512vbmi");
  BB_SUPPORTS("avx512vbmi2");
  BB_SUPPORTS("avx512vnni");
  BB_SUPPORTS("avx512bitalg");
  BB_SUPPORTS("avx512vpopcntdq");
  BB_SUPPORTS("avx512bf16");
  BB_SUPPORTS("avx512vp2intersect");
#undef BB_SUPPORTS
  // VEX-encoded F16C and AVX-VNNI also need the AVX state, which the build's "avx" entry checks.
  if (std::strcmp(feature, "f16c") == 0) return CpuidBit(1, 0, kEcx, bit_F16C);
  if (std::strcmp(feature, "movbe") == 0) return CpuidBit(1, 0, kEcx, bit_MOVBE);
  if (std::strcmp(feature, "lzcnt") == 0) return CpuidBit(0x80000001U, 0, kEcx, bit_LZCNT);
  if (std::strcmp(feature, "avxvnni") == 0) return CpuidBit(7, 1, kEax, bit_AVXVNNI);
#endif
  (void)feature;
  return false;
}

bool CheckCpuFeatures(const char* program, const char* const* features, std::FILE* out) {
#if BB_X86
  __builtin_cpu_init();  // may run before libgcc's own constructor has filled the feature bits
#endif
  bool complete = true;
  for (const char* const* f = features; *f != nullptr; ++f) {
    if (CpuHasFeature(*f)) continue;
    if (complete) {
      std::fprintf(out, "%s: error: built for instruction set %s, but this CPU lacks:", program,
                   BB_INSTRUCTION_SET);
      complete = false;
    }
    std::fprintf(out, " %s", *f);
  }
  if (!complete) {
    std::fprintf(out,
                 " (rebuild with -DBB_ARCH=portable, or x86-64-v2/x86-64-v3 if it has them)\n");
  }
  return complete;
}

}  // namespace bb

// Priority 101, the first one not reserved to the implementation: the linker runs it before the
// default-priority initializers of every object (namespace-scope std::vector and std::string
// constants compiled with the build's flags), so even those cannot stop the program with SIGILL.
// C linkage, so that bb::core's link option can name it (-u) and pull this object into every
// executable that links the library.
extern "C" __attribute__((constructor(101))) void bb_refuse_cpu_without_build_features() {
  if (!bb::CheckCpuFeatures(program_invocation_short_name, bb::kBuildFeatures, stderr)) {
    std::exit(2);
  }
}
