/* keyring.c - prepared keys and the message -> key table (keyring.h). */
#include <gadpp_host/keyring.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp_msgs/channels.h>

static int prepare(gadpp_auth_key *k, const uint8_t raw[GADPP_AUTH_KEY_LEN])
{
    return gadpp_auth_key_init(k, raw, GADPP_AUTH_KEY_LEN);
}

int gadpp_keyring_init(gadpp_keyring *kr, const gadpp_keyset *ks, char *err, size_t errlen)
{
    const uint8_t *k;
    memset(kr, 0, sizeof *kr);
    kr->cluster_id = -1;
    if (!ks || ks->n < 1) {
        snprintf(err, errlen, "key set: empty");
        return -1;
    }
    if ((k = gadpp_keyset_find(ks, GADPP_KEY_MASTER, 0))) {
        memcpy(kr->master, k, GADPP_AUTH_KEY_LEN);
        kr->has_master = 1;
        if (!(kr->nodes = calloc(GADPP_SENDER_NODE_MAX + 1, sizeof *kr->nodes))) {
            snprintf(err, errlen, "key set: out of memory for the node keys");
            gadpp_keyring_free(kr);
            return -1;
        }
    }
    if ((k = gadpp_keyset_find(ks, GADPP_KEY_PATH, 0))) {
        if (prepare(&kr->path, k) != 0)
            goto bad;
        kr->has_path = 1;
    }
    for (int i = 0; i < ks->n; i++) {
        const struct gadpp_keyset_rec *r = &ks->rec[i];
        if (r->kind == GADPP_KEY_NODE) {
            if (kr->has_node || r->id < 1 || r->id > GADPP_SENDER_NODE_MAX) {
                snprintf(err, errlen, "key set: node key %d: a second one, or id outside 1..%d",
                         (int)r->id, GADPP_SENDER_NODE_MAX);
                gadpp_keyring_free(kr);
                return -1;
            }
            if (prepare(&kr->node, r->key) != 0)
                goto bad;
            kr->node_id = r->id;
            kr->has_node = 1;
        } else if (r->kind == GADPP_KEY_CLUSTER) {
            if (kr->has_cluster) {
                snprintf(err, errlen, "key set: a second cluster key (%d)", (int)r->id);
                gadpp_keyring_free(kr);
                return -1;
            }
            if (prepare(&kr->cluster, r->key) != 0)
                goto bad;
            kr->cluster_id = r->id;
            kr->has_cluster = 1;
        }
    }
    return 0;
bad:
    snprintf(err, errlen, "key set: a key was rejected");
    gadpp_keyring_free(kr);
    return -1;
}

int gadpp_keyring_load(gadpp_keyring *kr, const char *path, char *err, size_t errlen)
{
    gadpp_keyset ks;
    int rc;
    memset(kr, 0, sizeof *kr);
    if (gadpp_keyset_load(path, &ks, err, errlen) != 0)
        return -1;
    rc = gadpp_keyring_init(kr, &ks, err, errlen);
    gadpp_keyset_wipe(&ks);
    return rc;
}

void gadpp_keyring_free(gadpp_keyring *kr)
{
    if (!kr)
        return;
    if (kr->nodes) {
        gadpp_wipe(kr->nodes, (GADPP_SENDER_NODE_MAX + 1) * sizeof *kr->nodes);
        free(kr->nodes);
    }
    gadpp_wipe(kr, sizeof *kr);
    kr->cluster_id = -1;
}

static const gadpp_auth_key *derived(gadpp_auth_key *slot, const uint8_t master[GADPP_AUTH_KEY_LEN],
                                     gadpp_key_kind kind, int32_t id)
{
    uint8_t raw[GADPP_AUTH_KEY_LEN];
    int rc = gadpp_kdf_derive(master, kind, id, raw);
    if (rc == 0)
        rc = prepare(slot, raw);
    gadpp_wipe(raw, sizeof raw);
    return rc == 0 ? slot : NULL;
}

const gadpp_auth_key *gadpp_keyring_key(gadpp_keyring *kr, gadpp_key_kind kind, int32_t id)
{
    int i;
    if (!kr)
        return NULL;
    switch (kind) {
    case GADPP_KEY_PATH:
        if (kr->has_path)
            return &kr->path;
        if (kr->has_master && derived(&kr->path, kr->master, GADPP_KEY_PATH, 0)) {
            kr->has_path = 1;
            return &kr->path;
        }
        return NULL;
    case GADPP_KEY_NODE:
        if (id < 1 || id > GADPP_SENDER_NODE_MAX)
            return NULL;
        if (kr->has_node && kr->node_id == id)
            return &kr->node;
        if (!kr->has_master)
            return NULL;
        if (kr->nodes[id].ready)
            return &kr->nodes[id];
        return derived(&kr->nodes[id], kr->master, GADPP_KEY_NODE, id);
    case GADPP_KEY_CLUSTER:
        if (id < 0)
            return NULL;
        if (kr->has_cluster && kr->cluster_id == id)
            return &kr->cluster;
        if (!kr->has_master)
            return NULL;
        for (i = 0; i < kr->n_clusters; i++)
            if (kr->clusters[i].id == id)
                return &kr->clusters[i].k;
        /* a small cache, round robin: a scenario has a few clusters, and a
         * flood of made-up cluster ids only costs derivations */
        i = kr->n_clusters < GADPP_KEYRING_CLUSTER_CACHE ? kr->n_clusters++ : kr->next_cluster;
        kr->next_cluster = (i + 1) % GADPP_KEYRING_CLUSTER_CACHE;
        kr->clusters[i].id = -1;
        if (!derived(&kr->clusters[i].k, kr->master, GADPP_KEY_CLUSTER, id))
            return NULL;
        kr->clusters[i].id = id;
        return &kr->clusters[i].k;
    default:
        return NULL;
    }
}

static int32_t be32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]);
}

const gadpp_auth_key *gadpp_keyring_for(gadpp_keyring *kr, const char *channel,
                                        const uint8_t *msg, size_t len, int *checked)
{
    int dummy;
    if (!checked)
        checked = &dummy;
    *checked = 0;
    if (!channel || strncmp(channel, "GADPP_", 6) != 0 || !strcmp(channel, GADPP_CHAN_TRUTH) ||
        !strcmp(channel, GADPP_CHAN_SCAN))
        return NULL;
    *checked = 1;
    if (!msg || len < GADPP_AUTH_MIN_MSG)
        return NULL;
    if (!strcmp(channel, GADPP_CHAN_PATH) || !strcmp(channel, GADPP_CHAN_TRACKS) ||
        !strcmp(channel, GADPP_CHAN_ROBOT_STATE) || !strcmp(channel, GADPP_CHAN_ROBOT_TRACKS))
        return gadpp_keyring_key(kr, GADPP_KEY_PATH, 0);
    if (!strcmp(channel, GADPP_CHAN_ALERT))
        return gadpp_keyring_key(kr, GADPP_KEY_NODE, be32(msg + 10));
    if (!strcmp(channel, GADPP_CHAN_REPORT) || !strcmp(channel, GADPP_CHAN_HEARTBEAT)) {
        if (len < GADPP_KEYRING_CLUSTER_OFFSET + 4)
            return NULL;
        return gadpp_keyring_key(kr, GADPP_KEY_CLUSTER, be32(msg + GADPP_KEYRING_CLUSTER_OFFSET));
    }
    return NULL;    /* a GADPP_ channel this build does not know: nobody's key */
}

int gadpp_keyring_verify(gadpp_keyring *kr, const char *channel, const uint8_t *msg, size_t len)
{
    int checked;
    const gadpp_auth_key *k = gadpp_keyring_for(kr, channel, msg, len, &checked);
    if (!checked)
        return 0;
    if (!k)
        return GADPP_ERR_AUTH;
    return gadpp_auth_verify(k, msg, len) == 0 ? 0 : GADPP_ERR_AUTH;
}

int gadpp_keyring_sign(gadpp_keyring *kr, const char *channel, uint8_t *msg, size_t len)
{
    int checked;
    const gadpp_auth_key *k;
    if (!msg || len < GADPP_AUTH_MIN_MSG)
        return GADPP_ERR_INVAL;
    k = gadpp_keyring_for(kr, channel, msg, len, &checked);
    if (!checked)
        return 0;
    if (!k)
        return GADPP_ERR_AUTH;
    return gadpp_auth_sign(k, msg, len);
}
