/* keyring.c - prepared keys, the message -> key table and key epochs
 * (keyring.h). */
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

static void epoch_free(gadpp_keyring_epoch *e)
{
    if (e->nodes) {
        gadpp_wipe(e->nodes, (GADPP_SENDER_NODE_MAX + 1) * sizeof *e->nodes);
        free(e->nodes);
    }
    gadpp_wipe(e, sizeof *e);
}

/* Prepares *e from the records of `epoch` in *ks; kr's node and cluster
 * ids are set (or checked against) on the way. Returns 0 or -1 with err. */
static int epoch_init(gadpp_keyring *kr, gadpp_keyring_epoch *e, const gadpp_keyset *ks,
                      unsigned epoch, char *err, size_t errlen)
{
    const uint8_t *k;
    int i;
    e->epoch = epoch;
    if ((k = gadpp_keyset_find_epoch(ks, GADPP_KEY_MASTER, 0, epoch))) {
        memcpy(e->master, k, GADPP_AUTH_KEY_LEN);
        e->has_master = 1;
        if (!(e->nodes = calloc(GADPP_SENDER_NODE_MAX + 1, sizeof *e->nodes))) {
            snprintf(err, errlen, "key set: out of memory for the node keys");
            return -1;
        }
    }
    if ((k = gadpp_keyset_find_epoch(ks, GADPP_KEY_PATH, 0, epoch))) {
        if (prepare(&e->path, k) != 0)
            goto bad;
        e->has_path = 1;
    }
    for (i = 0; i < ks->n; i++) {
        const struct gadpp_keyset_rec *r = &ks->rec[i];
        if (r->epoch != epoch)
            continue;
        if (r->kind == GADPP_KEY_NODE) {
            if (e->has_node || r->id < 1 || r->id > GADPP_SENDER_NODE_MAX ||
                (kr->node_id && kr->node_id != r->id)) {
                snprintf(err, errlen, "key set: node key %d: a second one, or id outside 1..%d",
                         (int)r->id, GADPP_SENDER_NODE_MAX);
                return -1;
            }
            if (prepare(&e->node, r->key) != 0)
                goto bad;
            kr->node_id = r->id;
            e->has_node = 1;
        } else if (r->kind == GADPP_KEY_CLUSTER) {
            if (e->has_cluster || (kr->cluster_id >= 0 && kr->cluster_id != r->id)) {
                snprintf(err, errlen, "key set: a second cluster key (%d)", (int)r->id);
                return -1;
            }
            if (prepare(&e->cluster, r->key) != 0)
                goto bad;
            kr->cluster_id = r->id;
            e->has_cluster = 1;
        }
    }
    return 0;
bad:
    snprintf(err, errlen, "key set: a key was rejected");
    return -1;
}

int gadpp_keyring_init(gadpp_keyring *kr, const gadpp_keyset *ks, char *err, size_t errlen)
{
    unsigned ep[2];
    int i, n;
    memset(kr, 0, sizeof *kr);
    kr->cluster_id = -1;
    n = gadpp_keyset_epochs(ks, ep);
    if (!ks || n < 1) {
        snprintf(err, errlen, "key set: empty");
        return -1;
    }
    if (n > 2 || (n == 2 && (!ks->has_schedule || gadpp_key_schedule_check(&ks->schedule) != 0))) {
        snprintf(err, errlen, "key set: more than two epochs, or two without a valid schedule");
        return -1;
    }
    kr->has_master = 1;
    for (i = 0; i < n; i++) {
        if (epoch_init(kr, &kr->ep[i], ks, ep[i], err, errlen) != 0) {
            kr->n_epochs = i + 1;
            gadpp_keyring_free(kr);
            return -1;
        }
        kr->has_master &= kr->ep[i].has_master;
    }
    kr->n_epochs = n;
    if (n == 2)
        kr->schedule = ks->schedule;
    return 0;
}

int gadpp_keyring_load(gadpp_keyring *kr, const char *path, char *err, size_t errlen)
{
    gadpp_keyset ks;
    int rc;
    memset(kr, 0, sizeof *kr);
    kr->cluster_id = -1;
    if (gadpp_keyset_load(path, &ks, err, errlen) != 0)
        return -1;
    rc = gadpp_keyring_init(kr, &ks, err, errlen);
    gadpp_keyset_wipe(&ks);
    return rc;
}

void gadpp_keyring_free(gadpp_keyring *kr)
{
    int i;
    if (!kr)
        return;
    for (i = 0; i < 2; i++)
        epoch_free(&kr->ep[i]);
    gadpp_wipe(kr, sizeof *kr);
    kr->cluster_id = -1;
}

static unsigned newest(const gadpp_keyring *kr)
{
    return kr->n_epochs > 0 ? kr->ep[kr->n_epochs - 1].epoch : 0;
}

static int same_key(const gadpp_auth_key *a, const gadpp_auth_key *b)
{
    return !memcmp(a->inner.h, b->inner.h, sizeof a->inner.h) &&
           !memcmp(a->outer.h, b->outer.h, sizeof a->outer.h);
}

/* 1 when the epoch both hold is the same keys in both (a file that gives
 * epoch e other keys than the ones in use is a mistake, not a rotation).
 * A master's keyring is judged by its master: what it derived on use
 * (has_path and the caches) depends on the traffic it has seen. */
static int same_epoch(const gadpp_keyring_epoch *a, const gadpp_keyring_epoch *b)
{
    if (a->has_master || b->has_master)
        return a->has_master && b->has_master &&
               !memcmp(a->master, b->master, GADPP_AUTH_KEY_LEN);
    if (a->has_path != b->has_path || a->has_node != b->has_node ||
        a->has_cluster != b->has_cluster)
        return 0;
    return (!a->has_path || same_key(&a->path, &b->path)) &&
           (!a->has_node || same_key(&a->node, &b->node)) &&
           (!a->has_cluster || same_key(&a->cluster, &b->cluster));
}

int gadpp_keyring_reload(gadpp_keyring *kr, const char *path,
                         int (*same_role)(const gadpp_keyring *), char *err, size_t errlen)
{
    gadpp_keyring next;
    int i, j;
    if (!kr) {
        snprintf(err, errlen, "key reload: no keyring");
        return -1;
    }
    if (gadpp_keyring_load(&next, path, err, errlen) != 0)
        return -1;
    if (newest(&next) < newest(kr)) {
        snprintf(err, errlen, "%s: its newest key epoch %u is older than epoch %u in use: a "
                 "reload never goes back", path, newest(&next), newest(kr));
        goto refuse;
    }
    if (same_role && !same_role(&next)) {
        snprintf(err, errlen, "%s: not this process's keys (another role's file)", path);
        goto refuse;
    }
    if (next.node_id != kr->node_id || next.cluster_id != kr->cluster_id) {
        snprintf(err, errlen, "%s: keys of node %d cluster %d, this process holds node %d "
                 "cluster %d", path, (int)next.node_id, (int)next.cluster_id, (int)kr->node_id,
                 (int)kr->cluster_id);
        goto refuse;
    }
    for (i = 0; i < next.n_epochs; i++)
        for (j = 0; j < kr->n_epochs; j++)
            if (next.ep[i].epoch == kr->ep[j].epoch && !same_epoch(&next.ep[i], &kr->ep[j])) {
                snprintf(err, errlen, "%s: its epoch %u holds other keys than the epoch %u in "
                         "use", path, next.ep[i].epoch, kr->ep[j].epoch);
                goto refuse;
            }
    next.macs = kr->macs;
    gadpp_keyring_set_time(&next, kr->now_us);
    gadpp_keyring_free(kr);
    *kr = next;
    return 0;
refuse:
    gadpp_keyring_free(&next);
    return -1;
}

int gadpp_keyring_set_time(gadpp_keyring *kr, int64_t now_us)
{
    if (!kr)
        return 0;
    kr->now_us = now_us;
    if (kr->n_epochs != 2 || now_us < kr->schedule.old_until_us)
        return 0;
    epoch_free(&kr->ep[0]);
    kr->ep[0] = kr->ep[1];
    memset(&kr->ep[1], 0, sizeof kr->ep[1]);
    memset(&kr->schedule, 0, sizeof kr->schedule);
    kr->n_epochs = 1;
    return 1;
}

/* The slot of ep[] that signs at the keyring's time. */
static int signer(const gadpp_keyring *kr)
{
    return kr->n_epochs == 2 ? gadpp_key_schedule_signer(&kr->schedule, kr->now_us) : 0;
}

unsigned gadpp_keyring_sign_epoch(const gadpp_keyring *kr)
{
    return kr && kr->n_epochs > 0 ? kr->ep[signer(kr)].epoch : 0;
}

const char *gadpp_keyring_describe(const gadpp_keyring *kr, char *buf, size_t cap)
{
    if (!kr || kr->n_epochs < 1)
        snprintf(buf, cap, "no keys");
    else if (kr->n_epochs == 1)
        snprintf(buf, cap, "epoch %u", kr->ep[0].epoch);
    else
        snprintf(buf, cap, "epochs %u -> %u (accept from %.1f s, sign from %.1f s, old until "
                 "%.1f s)", kr->ep[0].epoch, kr->ep[1].epoch,
                 (double)kr->schedule.accept_from_us / 1e6,
                 (double)kr->schedule.sign_from_us / 1e6,
                 (double)kr->schedule.old_until_us / 1e6);
    return buf;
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

static const gadpp_auth_key *epoch_key(gadpp_keyring *kr, gadpp_keyring_epoch *e,
                                       gadpp_key_kind kind, int32_t id)
{
    int i;
    switch (kind) {
    case GADPP_KEY_PATH:
        if (e->has_path)
            return &e->path;
        if (e->has_master && derived(&e->path, e->master, GADPP_KEY_PATH, 0)) {
            e->has_path = 1;
            return &e->path;
        }
        return NULL;
    case GADPP_KEY_NODE:
        if (id < 1 || id > GADPP_SENDER_NODE_MAX)
            return NULL;
        if (e->has_node && kr->node_id == id)
            return &e->node;
        if (!e->has_master)
            return NULL;
        if (e->nodes[id].ready)
            return &e->nodes[id];
        return derived(&e->nodes[id], e->master, GADPP_KEY_NODE, id);
    case GADPP_KEY_CLUSTER:
        if (id < 0)
            return NULL;
        if (e->has_cluster && kr->cluster_id == id)
            return &e->cluster;
        if (!e->has_master)
            return NULL;
        for (i = 0; i < e->n_clusters; i++)
            if (e->clusters[i].id == id)
                return &e->clusters[i].k;
        /* a small cache, round robin: a scenario has a few clusters, and a
         * flood of made-up cluster ids only costs derivations */
        i = e->n_clusters < GADPP_KEYRING_CLUSTER_CACHE ? e->n_clusters++ : e->next_cluster;
        e->next_cluster = (i + 1) % GADPP_KEYRING_CLUSTER_CACHE;
        e->clusters[i].id = -1;
        if (!derived(&e->clusters[i].k, e->master, GADPP_KEY_CLUSTER, id))
            return NULL;
        e->clusters[i].id = id;
        return &e->clusters[i].k;
    default:
        return NULL;
    }
}

const gadpp_auth_key *gadpp_keyring_key(gadpp_keyring *kr, gadpp_key_kind kind, int32_t id)
{
    if (!kr || kr->n_epochs < 1)
        return NULL;
    return epoch_key(kr, &kr->ep[signer(kr)], kind, id);
}

static int32_t be32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]);
}

/* The key of epoch slot `slot` for a message on `channel` (keyring.h's
 * table); *checked as gadpp_keyring_for says. */
static const gadpp_auth_key *key_for(gadpp_keyring *kr, int slot, const char *channel,
                                     const uint8_t *msg, size_t len, int *checked)
{
    gadpp_keyring_epoch *e;
    *checked = 0;
    if (!channel || strncmp(channel, "GADPP_", 6) != 0 || !strcmp(channel, GADPP_CHAN_TRUTH) ||
        !strcmp(channel, GADPP_CHAN_SCAN))
        return NULL;
    *checked = 1;
    if (!kr || slot >= kr->n_epochs || !msg || len < GADPP_AUTH_MIN_MSG)
        return NULL;
    e = &kr->ep[slot];
    if (!strcmp(channel, GADPP_CHAN_PATH) || !strcmp(channel, GADPP_CHAN_TRACKS) ||
        !strcmp(channel, GADPP_CHAN_ROBOT_STATE) || !strcmp(channel, GADPP_CHAN_ROBOT_TRACKS))
        return epoch_key(kr, e, GADPP_KEY_PATH, 0);
    if (!strcmp(channel, GADPP_CHAN_ALERT))
        return epoch_key(kr, e, GADPP_KEY_NODE, be32(msg + 10));
    if (!strcmp(channel, GADPP_CHAN_REPORT) || !strcmp(channel, GADPP_CHAN_HEARTBEAT)) {
        if (len < GADPP_KEYRING_CLUSTER_OFFSET + 4)
            return NULL;
        return epoch_key(kr, e, GADPP_KEY_CLUSTER, be32(msg + GADPP_KEYRING_CLUSTER_OFFSET));
    }
    return NULL;    /* a GADPP_ channel this build does not know: nobody's key */
}

const gadpp_auth_key *gadpp_keyring_for(gadpp_keyring *kr, const char *channel,
                                        const uint8_t *msg, size_t len, int *checked)
{
    int dummy;
    if (!checked)
        checked = &dummy;
    return key_for(kr, kr ? signer(kr) : 0, channel, msg, len, checked);
}

int gadpp_keyring_verify(gadpp_keyring *kr, const char *channel, const uint8_t *msg, size_t len)
{
    const gadpp_auth_key *k[2] = {NULL, NULL};
    int checked, slot, macs = 0;
    k[0] = key_for(kr, 0, channel, msg, len, &checked);
    if (!checked)
        return 0;
    if (kr && kr->n_epochs == 2)
        k[1] = key_for(kr, 1, channel, msg, len, &checked);
    if (!k[0] && !k[1])
        return GADPP_ERR_AUTH;
    slot = gadpp_key_schedule_verify(kr->n_epochs == 2 ? &kr->schedule : NULL, kr->now_us, k[0],
                                     k[1], msg, len, &macs);
    kr->macs += macs;
    return slot >= 0 ? 0 : GADPP_ERR_AUTH;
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
