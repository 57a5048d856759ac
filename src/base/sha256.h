/*
 * sha256.h - SHA-256 (FIPS 180-4), for the digest a live log keeps of the
 * configuration it ran (livelog.h, the config block).
 * fs_sha256_hex("abc") = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad".
 */
#ifndef FS_SHA256_H
#define FS_SHA256_H

#include <stddef.h>
#include <stdint.h>

/* The digest of data[0..n) as 64 lowercase hex digits and a NUL. */
void fs_sha256_hex(const void *data, size_t n, char out[65]);

/* The 32-byte digest. */
void fs_sha256(const void *data, size_t n, uint8_t out[32]);

#endif
