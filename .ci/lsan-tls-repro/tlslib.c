// SPDX-License-Identifier: MIT
/* A library with a thread-local block. Loaded with dlopen, each thread's copy of the block is
 * allocated by glibc with malloc (AddressSanitizer's) on the thread's first use, through
 * __tls_get_addr, which the sanitizer runtime intercepts. */
__thread char block[48]; /* exported: the stores below are kept */

void touch_block(void) { block[0] = 1; }

/* Keeps p only in this thread's block: a root LeakSanitizer must find. */
void keep_in_block(void *p) { *(void **)(block + 8) = p; }
