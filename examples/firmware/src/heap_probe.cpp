/// \file heap_probe.cpp
/// The no-heap guard's own test (scripts/firmware-qemu.sh): an image that
/// allocates. Its link map must show the reference the check looks for, and
/// running it must end in the trap of src/no_heap.cpp (exit status 3).
#include <cstdlib>

int main() {
  void* volatile p = std::malloc(16);
  return p != nullptr ? 0 : 1;
}
