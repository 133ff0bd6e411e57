// Heap accounting for tests that prove code allocates nothing (runtime/, generated code).
//
// A test binary that links the `anfis_test_heap` library gets, from heap_counter.cc, a global
// operator new / new[] in every form (plain, nothrow, aligned) and, through the linker's --wrap
// (the library's link options), malloc, calloc and realloc of the binary's own objects, all
// counting one call per allocation. Shared libraries' internal allocations are not seen, which is
// why the code under test must be inlined or compiled into the binary (the runtime is
// header-only, generated code is a static library).
//
// Two counters:
//  - HeapCalls(): every allocation since the program started, always counting (compare values
//    taken before and after the code under test);
//  - HeapCount(): allocations while SetHeapCounting(true) is in force, since ResetHeapCount().
// Every test that relies on the counter should first show that it counts (allocate while
// watching, expect a count > 0).
#pragma once

namespace anfis::test {

long HeapCalls();
void ResetHeapCount();
void SetHeapCounting(bool on);
long HeapCount();

}  // namespace anfis::test
