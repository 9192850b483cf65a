// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace dexplan {

/// Keeps freed memory in the process heap: raises glibc's malloc trim threshold (512 MiB),
/// top pad (64 MiB) and mmap threshold (256 MiB). Ipopt and MUMPS allocate and free their
/// workspaces on every solve; with glibc's defaults each solve returns memory to the kernel
/// and faults it back in (brk, munmap, page faults), a large part of the sampling time
/// (docs/BENCHMARKS.md, "Allocator"). Process-wide, idempotent, thread-safe; a no-op
/// outside glibc. The process keeps up to the trim threshold of freed memory mapped.
void TuneAllocatorForSolvers();

}  // namespace dexplan
