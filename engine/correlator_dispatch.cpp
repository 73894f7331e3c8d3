// Picks the correlator's kernels for this processor once (correlator_kernels.hpp).
#include "correlator_kernels.hpp"

namespace edmd::kernels {
namespace avx512 { extern const Kernels kernels; }
namespace avx2 { extern const Kernels kernels; }
namespace portable { extern const Kernels kernels; }

int runnable_kernels(const Kernels** out, int capacity) {
    int count = 0;
    __builtin_cpu_init();
    if (count < capacity && __builtin_cpu_supports("avx512f")) out[count++] = &avx512::kernels;
    if (count < capacity && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) out[count++] = &avx2::kernels;
    if (count < capacity) out[count++] = &portable::kernels;
    return count;
}

const Kernels& correlator_kernels() {
    static const Kernels* const fastest = [] {
        const Kernels* best[1];
        runnable_kernels(best, 1);
        return best[0];
    }();
    return *fastest;
}

}  // namespace edmd::kernels
