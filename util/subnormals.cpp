#include "util/subnormals.h"

#include <omp.h>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace kerb::util {
namespace {

#if defined(__SSE2__)
constexpr unsigned int kFlushBits = 0x8040;  // MXCSR's FTZ (bit 15) and DAZ (bit 6)
unsigned int get_mode() { return _mm_getcsr(); }
void set_mode(unsigned int m) { _mm_setcsr(m); }
#else
constexpr unsigned int kFlushBits = 0;  // elsewhere the IEEE default stays
unsigned int get_mode() { return 0; }
void set_mode(unsigned int) {}
#endif

}  // namespace

// Both steps are needed: LLVM's libomp restores the calling thread's MXCSR when a parallel region
// ends (and copies it into its workers at each region's start), so only a mode set outside the
// region lasts there; GCC's libgomp copies nothing, so its workers must each set their own.
void flush_subnormals_in_all_threads() {
  set_mode(get_mode() | kFlushBits);
#pragma omp parallel num_threads(omp_get_max_threads())
  set_mode(get_mode() | kFlushBits);
}

bool subnormals_flushed() { return kFlushBits != 0 && (get_mode() & kFlushBits) == kFlushBits; }

IeeeSubnormals::IeeeSubnormals() : saved_(get_mode()) { set_mode(saved_ & ~kFlushBits); }
IeeeSubnormals::~IeeeSubnormals() { set_mode(saved_); }

}  // namespace kerb::util
