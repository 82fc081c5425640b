/*
 * keyring.h - the keys a process holds (keyfile.h), prepared for signing and
 * checking, and which key belongs to which message (kdf.h's table).
 *
 * A message's key follows from its channel and from fields at fixed
 * offsets of its encoding (auth.h's header table), so a receiver picks the
 * key before it believes anything in the message:
 *   GADPP_PATH, GADPP_TRACKS, GADPP_ROBOT_STATE, GADPP_ROBOT_TRACKS  K_path
 *   GADPP_ALERT                     K_node(header.sender)
 *   GADPP_REPORT, GADPP_HEARTBEAT   K_cluster(cluster_id), the int32 after
 *                                   node_id: byte 58 in both messages
 *   GADPP_TRUTH, GADPP_SCAN         none: the simulated world's own feeds,
 *                                   standing in for physics, not radio
 * A keyring made from the master derives any key on first use and keeps
 * it; one made from a role file knows only that file's keys, so a node's
 * keyring cannot check (or sign) a path.
 *
 * Rotation (gadpp/keysched.h). A keyring holds one key epoch, or two during
 * a rotation, with the schedule between them from its file (keyfile.h). It
 * judges the schedule by the time its process last gave it
 * (gadpp_keyring_set_time, the shared clock): signing uses the epoch that
 * signs then, checking tries that epoch's key and, during the overlap, the
 * other's. At old_until the old epoch's keys are wiped and the new one is
 * the keyring's only epoch. A process learns of a new key file by
 * gadpp_keyring_reload (on SIGHUP in the processes of this tree), which
 * keeps the keys it has when the new file cannot be used.
 *
 * Host code (heap: the derived node keys). Not thread-safe.
 */
#ifndef GADPP_HOST_KEYRING_H
#define GADPP_HOST_KEYRING_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/auth.h>
#include <gadpp/kdf.h>
#include <gadpp/keysched.h>
#include <gadpp_host/keyfile.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Where report_t's and heartbeat_t's cluster_id lies in their encoding.
#define GADPP_KEYRING_CLUSTER_OFFSET 58
#define GADPP_KEYRING_CLUSTER_CACHE 64

/// The keys of one key epoch (keysched.h).
typedef struct gadpp_keyring_epoch {
    unsigned epoch;                 ///< 1.. (keyfile.h)
    int has_master;
    uint8_t master[GADPP_AUTH_KEY_LEN];
    int has_path;
    gadpp_auth_key path;
    int has_node;
    gadpp_auth_key node;
    int has_cluster;
    gadpp_auth_key cluster;
    gadpp_auth_key *nodes;          ///< master: K_node(1..999), derived on use
    struct gadpp_keyring_cached {
        int32_t id;
        gadpp_auth_key k;
    } clusters[GADPP_KEYRING_CLUSTER_CACHE];
    int n_clusters, next_cluster;
} gadpp_keyring_epoch;

typedef struct gadpp_keyring {
    int has_master;                 ///< every epoch held has its master
    int32_t node_id;                ///< of a node's file, else 0
    int32_t cluster_id;             ///< of a node's file, else -1
    /// ep[0] the current epoch; during a rotation ep[1] the next one.
    gadpp_keyring_epoch ep[2];
    int n_epochs;                   ///< 1, or 2 during a rotation
    gadpp_key_schedule schedule;    ///< from ep[0] to ep[1], when n_epochs is 2
    int64_t now_us;                 ///< gadpp_keyring_set_time's [0]
    long macs;                      ///< MACs computed by gadpp_keyring_verify
} gadpp_keyring;

/// Prepares *kr from *ks (which the caller may wipe afterwards). Returns 0,
/// or -1 with err (out of memory, a key rejected).
int gadpp_keyring_init(gadpp_keyring *kr, const gadpp_keyset *ks, char *err, size_t errlen);

/// gadpp_keyset_load then gadpp_keyring_init. Returns 0 or -1 with err.
int gadpp_keyring_load(gadpp_keyring *kr, const char *path, char *err, size_t errlen);

/// Wipes and frees. NULL-safe.
void gadpp_keyring_free(gadpp_keyring *kr);

/// Loads the key file `path` in place of *kr's keys: the file is read and
/// prepared first, and *kr changes only when all of it is good and it does
/// not go back: its newest epoch must be at least *kr's newest. When
/// `same_role` is not NULL, it must also return 1 for the new keyring
/// (e.g. "holds the path key and no master" for the robot). *kr keeps its
/// time. Returns 0, or -1 with err naming the file and the reason, *kr
/// unchanged (a process keeps running on the keys it had).
int gadpp_keyring_reload(gadpp_keyring *kr, const char *path,
                         int (*same_role)(const gadpp_keyring *), char *err, size_t errlen);

/// Sets the time the rotation schedule is judged by (microseconds of the
/// shared clock). From the schedule's old_until on, the old epoch is
/// wiped and dropped. Returns 1 when that happened in this call, else 0.
int gadpp_keyring_set_time(gadpp_keyring *kr, int64_t now_us);

/// The epoch that signs at the keyring's time (0 for NULL).
unsigned gadpp_keyring_sign_epoch(const gadpp_keyring *kr);

/// A line for a log saying which epochs *kr holds and its schedule, in
/// seconds of the shared clock: "epoch 1" or "epochs 1 -> 2 (accept from
/// 12.0 s, sign from 18.0 s, old until 22.0 s)". Returns buf.
const char *gadpp_keyring_describe(const gadpp_keyring *kr, char *buf, size_t cap);

/// The prepared key of `kind`/`id` (id ignored for PATH) of the epoch that
/// signs at the keyring's time, held or derived from the master; NULL when
/// this keyring cannot have it (MASTER is never handed out: it signs
/// nothing).
const gadpp_auth_key *gadpp_keyring_key(gadpp_keyring *kr, gadpp_key_kind kind, int32_t id);

/// The key a message on `channel` must carry (the table above), of the
/// epoch that signs at the keyring's time. Sets
/// *checked to 0 for a channel that carries no MAC (and returns NULL),
/// else to 1; NULL with *checked 1 means this keyring lacks the key or the
/// message is too short to say which key.
const gadpp_auth_key *gadpp_keyring_for(gadpp_keyring *kr, const char *channel,
                                        const uint8_t *msg, size_t len, int *checked);

/// Checks msg[0..len) as received on `channel`: under the signing epoch's
/// key, and during a rotation's overlap under the other epoch's too
/// (gadpp_key_schedule_verify; kr->macs counts the MACs). Returns 0 when
/// authentic or on a channel without MACs, GADPP_ERR_AUTH when the MAC does
/// not match or the key is not this keyring's to have.
int gadpp_keyring_verify(gadpp_keyring *kr, const char *channel, const uint8_t *msg, size_t len);

/// Signs an encoded message for `channel` in place. Returns 0 (also on a
/// channel without MACs, left unsigned), GADPP_ERR_AUTH when this keyring
/// lacks the key, GADPP_ERR_INVAL for a message too short.
int gadpp_keyring_sign(gadpp_keyring *kr, const char *channel, uint8_t *msg, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_KEYRING_H */
