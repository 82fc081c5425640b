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
 *    Every key of a version-1 file (and a bare master) is of key epoch 1.
 *  - a key file during a rotation (gadpp/keysched.h), version 2: the keys
 *    of one or two epochs (the current one and the next) and the schedule
 *    between them; a master file of this version holds a master per epoch:
 *      0  magic "GADPPKEY"          8
 *      8  version 2, count N        1 + 1, flags (1: a schedule), 1 zero byte
 *     12  accept_from, sign_from, old_until: big-endian i64 microseconds of
 *         the shared clock, 24 bytes (zero without a schedule)
 *     36  N records of 40 bytes: kind u8, 1 zero byte, epoch big-endian u16
 *         (1..65535), id big-endian u32, key 32 bytes
 *    Two epochs need a schedule, and each epoch the same kinds and ids.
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
#include <gadpp/keysched.h>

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

/// Most records a key file carries (a node's two, for two epochs, with room).
#define GADPP_KEYSET_MAX 8
#define GADPP_KEYSET_MAGIC "GADPPKEY"

/// The keys of one file, raw. Holds secrets: gadpp_keyset_wipe when done.
typedef struct gadpp_keyset {
    int n;
    struct gadpp_keyset_rec {
        gadpp_key_kind kind;
        int32_t id;
        uint16_t epoch;             ///< key epoch, 1.. (1 in a version-1 file)
        uint8_t key[GADPP_AUTH_KEY_LEN];
    } rec[GADPP_KEYSET_MAX];
    int has_schedule;               ///< 1 when the file holds two epochs
    gadpp_key_schedule schedule;    ///< from the older epoch to the newer
} gadpp_keyset;

/// Loads a master key file (one MASTER record) or a role key file into
/// *ks. Returns 0, or -1 with err saying "path: reason" (as
/// gadpp_keyfile_load, plus: bad magic, version, count, kind, epoch, size,
/// schedule out of order, two epochs without a schedule or with different
/// keys, more than two epochs).
int gadpp_keyset_load(const char *path, gadpp_keyset *ks, char *err, size_t errlen);

/// Writes *ks as a role key file at `path` (which must not exist), mode
/// 0600: version 1 when every key is of epoch 1 (0 counts as 1) and there is no schedule
/// (what every reader before rotation understands), else version 2. Returns
/// 0, or -1 with err; a partly written file is removed.
int gadpp_keyset_write(const char *path, const gadpp_keyset *ks, char *err, size_t errlen);

/// The raw key of `kind` and `id` in *ks (id ignored for MASTER and PATH)
/// of the file's newest epoch, or NULL.
const uint8_t *gadpp_keyset_find(const gadpp_keyset *ks, gadpp_key_kind kind, int32_t id);

/// The same, of key epoch `epoch`, or NULL.
const uint8_t *gadpp_keyset_find_epoch(const gadpp_keyset *ks, gadpp_key_kind kind, int32_t id,
                                       unsigned epoch);

/// The epochs *ks holds, oldest first, into epochs[0..2). Returns their
/// number (1 or 2; 0 for an empty or NULL set).
int gadpp_keyset_epochs(const gadpp_keyset *ks, unsigned epochs[2]);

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

/// Fills buf[0..len) from /dev/urandom (a new master key). Returns 0, or
/// -1 with err.
int gadpp_keyfile_random(uint8_t *buf, size_t len, char *err, size_t errlen);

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
