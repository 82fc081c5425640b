/*
 * keyfile.h - the per-deployment message key (gadpp/auth.h) on disk.
 *
 * A key file holds exactly GADPP_AUTH_KEY_LEN (32) random bytes, nothing
 * else, and is readable by its owner only: whoever reads it can sign
 * alerts and paths. gadpp-keygen writes one; the processes load it from
 * --key FILE or, failing that, $GADPP_KEY_FILE. The key never appears in
 * the source, the command line or a log.
 *
 * Host code (POSIX I/O). Reentrant: no state outside the arguments.
 */
#ifndef GADPP_HOST_KEYFILE_H
#define GADPP_HOST_KEYFILE_H

#include <stddef.h>

#include <gadpp/auth.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Environment variable naming the key file when --key is not given.
#define GADPP_KEY_FILE_ENV "GADPP_KEY_FILE"

/// The key file a process should use: `arg` (its --key option) when not
/// NULL, else $GADPP_KEY_FILE when set and not empty, else NULL (run
/// unauthenticated). The result points into arg or the environment.
const char *gadpp_keyfile_path(const char *arg);

/// Loads `path` into *k. Returns 0, or -1 with err saying "path: reason"
/// (cannot open, not a regular file, readable by group or others, not
/// exactly 32 bytes). The raw key bytes are wiped from the stack after use.
int gadpp_keyfile_load(const char *path, gadpp_auth_key *k, char *err, size_t errlen);

/// Creates `path` (which must not exist) with mode 0600 holding 32 bytes
/// from /dev/urandom. Returns 0, or -1 with err saying "path: reason"; a
/// partly written file is removed.
int gadpp_keyfile_create(const char *path, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_KEYFILE_H */
