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
 * Host code (heap: the derived node keys). Not thread-safe.
 */
#ifndef GADPP_HOST_KEYRING_H
#define GADPP_HOST_KEYRING_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/auth.h>
#include <gadpp/kdf.h>
#include <gadpp_host/keyfile.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Where report_t's and heartbeat_t's cluster_id lies in their encoding.
#define GADPP_KEYRING_CLUSTER_OFFSET 58
#define GADPP_KEYRING_CLUSTER_CACHE 64

typedef struct gadpp_keyring {
    int has_master;
    uint8_t master[GADPP_AUTH_KEY_LEN];
    int has_path;
    gadpp_auth_key path;
    int32_t node_id;                ///< of a node's file, else 0
    int has_node;
    gadpp_auth_key node;
    int32_t cluster_id;             ///< of a node's file, else -1
    int has_cluster;
    gadpp_auth_key cluster;
    gadpp_auth_key *nodes;          ///< master: K_node(1..999), derived on use
    struct gadpp_keyring_cached {
        int32_t id;
        gadpp_auth_key k;
    } clusters[GADPP_KEYRING_CLUSTER_CACHE];
    int n_clusters, next_cluster;
} gadpp_keyring;

/// Prepares *kr from *ks (which the caller may wipe afterwards). Returns 0,
/// or -1 with err (out of memory, a key rejected).
int gadpp_keyring_init(gadpp_keyring *kr, const gadpp_keyset *ks, char *err, size_t errlen);

/// gadpp_keyset_load then gadpp_keyring_init. Returns 0 or -1 with err.
int gadpp_keyring_load(gadpp_keyring *kr, const char *path, char *err, size_t errlen);

/// Wipes and frees. NULL-safe.
void gadpp_keyring_free(gadpp_keyring *kr);

/// The prepared key of `kind`/`id` (id ignored for PATH), held or derived
/// from the master; NULL when this keyring cannot have it (MASTER is never
/// handed out: it signs nothing).
const gadpp_auth_key *gadpp_keyring_key(gadpp_keyring *kr, gadpp_key_kind kind, int32_t id);

/// The key a message on `channel` must carry (the table above). Sets
/// *checked to 0 for a channel that carries no MAC (and returns NULL),
/// else to 1; NULL with *checked 1 means this keyring lacks the key or the
/// message is too short to say which key.
const gadpp_auth_key *gadpp_keyring_for(gadpp_keyring *kr, const char *channel,
                                        const uint8_t *msg, size_t len, int *checked);

/// Checks msg[0..len) as received on `channel`. Returns 0 when authentic
/// or on a channel without MACs, GADPP_ERR_AUTH when the MAC does not
/// match or the key is not this keyring's to have.
int gadpp_keyring_verify(gadpp_keyring *kr, const char *channel, const uint8_t *msg, size_t len);

/// Signs an encoded message for `channel` in place. Returns 0 (also on a
/// channel without MACs, left unsigned), GADPP_ERR_AUTH when this keyring
/// lacks the key, GADPP_ERR_INVAL for a message too short.
int gadpp_keyring_sign(gadpp_keyring *kr, const char *channel, uint8_t *msg, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_KEYRING_H */
