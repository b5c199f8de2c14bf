#pragma once
// An allocator for the large sample buffers of ehss.run(signals=True): whole pages from mmap,
// backed by transparent huge pages where the kernel allows (MADV_HUGEPAGE) and populated in
// one call (MADV_POPULATE_WRITE, Linux 5.14) before the run writes them. A 3-supply harmonic
// keeps 45 000 samples (13 MB): filled through fresh 4 kB page faults they cost about 22 ms of
// the 56 ms run on this VM (measured: glibc hands such blocks out as new mappings each call);
// populated up front they cost about 2 ms. Small blocks use operator new. Where an madvise is
// refused the memory works as plain anonymous pages.
#include <sys/mman.h>

#include <cstddef>
#include <new>

namespace ehss::python {

template <class T>
class PrefaultAllocator {
public:
    using value_type = T;
    PrefaultAllocator() = default;
    template <class U>
    PrefaultAllocator(const PrefaultAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kMapped) return static_cast<T*>(::operator new(bytes));
        void* p = ::mmap(nullptr, rounded(bytes), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        ::madvise(p, rounded(bytes), MADV_HUGEPAGE);
#endif
#ifdef MADV_POPULATE_WRITE
        ::madvise(p, rounded(bytes), MADV_POPULATE_WRITE);
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kMapped) {
            ::operator delete(p);
        } else {
            ::munmap(p, rounded(bytes));
        }
    }
    template <class U>
    bool operator==(const PrefaultAllocator<U>&) const noexcept {
        return true;
    }

private:
    static constexpr std::size_t kMapped = std::size_t{1} << 20;  // blocks from 1 MB are mapped
    static constexpr std::size_t kPage = std::size_t{2} << 20;    // rounded to huge pages
    static std::size_t rounded(std::size_t bytes) { return (bytes + kPage - 1) / kPage * kPage; }
};

}  // namespace ehss::python
