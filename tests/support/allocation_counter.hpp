#pragma once
// Counts heap allocations made by the calling thread, so a test can say that a steady-state loop
// allocates nothing: an allocation there is a call into the allocator's locks and, under memory
// pressure, a page fault, on the path a vehicle waits for.
//
// What counts: every form of global operator new that this program calls (std::string,
// std::vector, std::function, fmt and spdlog all allocate through it). The replacement lives in
// allocation_counter.cpp and is linked into this test program only. Direct malloc calls are not
// counted; nothing in the code under test makes them, and Eigen's fixed-size types do not allocate.
#include <cstdint>

namespace pf::test {

uint64_t thread_allocations();

// Allocations made by this thread since construction.
class AllocationScope {
 public:
  AllocationScope() : start_(thread_allocations()) {}
  uint64_t count() const { return thread_allocations() - start_; }

 private:
  uint64_t start_;
};

}  // namespace pf::test
