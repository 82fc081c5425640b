/*
 * keyfile.h - the deployment's keys (gadpp/auth.h, gadpp/kdf.h) on disk.
 *
 * Two kinds of file, both readable by their owner only (mode 0600, else
 * refused), both written by gadpp-keygen:
 *  - a master key file: exactly GADPP_AUTH_KEY_LEN (32) random bytes. Only
 *    the base station (and the run's recorder) hold it: every other key is
 *    derived from it (kdf.h).
 *  - a role key file: the keys one process needs and nothing else (the
 *    robot: K_path; node i of cluster c: K_node(i) and K_cluster(c)):
 *      0  magic "GADPPKEY"          8
 *      8  version 1, count N        1 + 1, then 2 zero bytes
 *     12  N records of 40 bytes: kind (gadpp_key_kind) u8, 3 zero bytes,
 *         id big-endian u32, key 32 bytes
 * A process finds its file through --key FILE or, failing that, in the
 * folder $GADPP_KEY_DIR under its role's name (GADPP_KEY_NAME_*), the
 * layout gadpp-keygen --deploy writes. Keys never appear in the source,
 * the command line or a log. Without a key file a process refuses to
 * run unless told --insecure (gadpp_keyfile_require).
 *
 * Host code (POSIX I/O). Reentrant: no state outside the arguments.
 */
#ifndef GADPP_HOST_KEYFILE_H
#define GADPP_HOST_KEYFILE_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/auth.h>

#ifdef __cplusplus
extern "C" {
#endif

#include <gadpp/kdf.h>

/// Environment variable naming the folder of a deployment's key files.
#define GADPP_KEY_DIR_ENV "GADPP_KEY_DIR"
#define GADPP_KEY_NAME_MASTER "master.key"  ///< the base station's
#define GADPP_KEY_NAME_ROBOT "robot.key"
#define GADPP_KEY_NAME_NODE "node-%d.key"   ///< printf pattern, the node id

/// The key file a process should use: `arg` (its --key option) when not
/// NULL, else $GADPP_KEY_DIR/`name` when the variable is set and not empty,
/// else NULL (no key). The result points into arg or into buf[0..cap).
const char *gadpp_keyfile_path(const char *arg, const char *name, char *buf, size_t cap);

/// The check every process makes after parsing its options: with no key
/// file (path NULL) and without --insecure (insecure 0), prints to stderr
/// "PROG: no key file: give --key FILE, set GADPP_KEY_DIR, or run with
/// --insecure" and returns -1; with --insecure, prints a warning that the
/// run is unauthenticated and returns 0; with a key file returns 0 quietly.
int gadpp_keyfile_require(const char *prog, const char *path, int insecure);

/// Most records a role key file carries (a node's two, with room).
#define GADPP_KEYSET_MAX 4
#define GADPP_KEYSET_MAGIC "GADPPKEY"

/// The keys of one file, raw. Holds secrets: gadpp_keyset_wipe when done.
typedef struct gadpp_keyset {
    int n;
    struct gadpp_keyset_rec {
        gadpp_key_kind kind;
        int32_t id;
        uint8_t key[GADPP_AUTH_KEY_LEN];
    } rec[GADPP_KEYSET_MAX];
} gadpp_keyset;

/// Loads a master key file (one MASTER record) or a role key file into
/// *ks. Returns 0, or -1 with err saying "path: reason" (as
/// gadpp_keyfile_load, plus: bad magic, version, count, kind or size).
int gadpp_keyset_load(const char *path, gadpp_keyset *ks, char *err, size_t errlen);

/// Writes *ks as a role key file at `path` (which must not exist), mode
/// 0600. Returns 0, or -1 with err; a partly written file is removed.
int gadpp_keyset_write(const char *path, const gadpp_keyset *ks, char *err, size_t errlen);

/// The raw key of `kind` and `id` in *ks (id ignored for MASTER and PATH),
/// or NULL.
const uint8_t *gadpp_keyset_find(const gadpp_keyset *ks, gadpp_key_kind kind, int32_t id);

/// Zeroes *ks.
void gadpp_keyset_wipe(gadpp_keyset *ks);

/// Loads `path` into *k. Returns 0, or -1 with err saying "path: reason"
/// (cannot open, not a regular file, readable by group or others, not
/// exactly 32 bytes). The raw key bytes are wiped from the stack after use.
int gadpp_keyfile_load(const char *path, gadpp_auth_key *k, char *err, size_t errlen);

/// Creates `path` (which must not exist) with mode 0600 holding 32 bytes
/// from /dev/urandom: a master key file. Returns 0, or -1 with err saying "path: reason"; a
/// partly written file is removed.
int gadpp_keyfile_create(const char *path, char *err, size_t errlen);

/// Writes buf[0..len) to a new file at `path` (which must not exist: a
/// deployment's key is never overwritten by accident), mode exactly 0600,
/// synced; on any failure nothing is left behind. For every secret this
/// project writes: key files, key sets, the M4's key page image. Returns
/// 0, or -1 with err saying "path: reason".
int gadpp_keyfile_write_secret(const char *path, const void *buf, size_t len, char *err,
                               size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_KEYFILE_H */
