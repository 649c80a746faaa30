// thicket::files: reading a memory-mapped file that may shrink under its mapping. When a mapped
// file is truncated (another program rewrites it in place), the kernel answers a read of a page
// past the new end with SIGBUS, whose default action kills the process: no check before a read
// can close that window, since the file can shrink between the check and the read. A guarded
// read turns that signal into a return value the caller makes an error naming the file.
//
// How: one process-wide SIGBUS handler (installed on the first guarded read, chained to the one
// before it) looks at the faulting address. When it lies in a range a guarded read on this thread
// has declared, it leaves the read with siglongjmp to the guard's sigsetjmp; any other SIGBUS gets
// what it would have had without thicket (the previous handler, or death by the signal).
//
// What a guarded read may do, because siglongjmp runs no destructor of the frames it leaves:
// compute on the mapping and allocate memory (lost on the fault, once, on an error that ends the
// work); not hold a lock, wait on other threads or start parallel work (TBB tasks) that reads the
// mapping (another thread's fault is not this guard's, and a jump out of a TBB wait would break
// the scheduler). Guards nest; the innermost one holding the address takes the fault.
#pragma once

#include <cstddef>
#include <type_traits>

namespace thicket::files {

// Runs read(context). Returns true when it ran to its end, false when it touched a page of
// [begin, begin + bytes) that the file no longer backs (its SIGBUS was caught). Exceptions
// thrown by read pass through.
bool guarded_mapped_read(const void* begin, size_t bytes, void (*read)(void*), void* context);

// The same for any callable.
template <class Read>
bool guarded_mapped_read(const void* begin, size_t bytes, Read&& read) {
  return guarded_mapped_read(
      begin, bytes, [](void* r) { (*static_cast<std::remove_reference_t<Read>*>(r))(); },
      const_cast<void*>(static_cast<const void*>(&read)));
}

}  // namespace thicket::files
