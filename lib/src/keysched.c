/* keysched.c - which key epoch signs and which are accepted (keysched.h). */
#include <gadpp/keysched.h>

#include <gadpp/error.h>

int gadpp_key_schedule_check(const gadpp_key_schedule *s)
{
    if (!s || s->accept_from_us > s->sign_from_us || s->sign_from_us > s->old_until_us)
        return GADPP_ERR_INVAL;
    return GADPP_OK;
}

int gadpp_key_schedule_signer(const gadpp_key_schedule *s, int64_t now_us)
{
    return s && now_us >= s->sign_from_us ? GADPP_KEYSCHED_NEW : GADPP_KEYSCHED_OLD;
}

int gadpp_key_schedule_accepts(const gadpp_key_schedule *s, int slot, int64_t now_us)
{
    if (!s)
        return slot == GADPP_KEYSCHED_OLD;
    if (slot == GADPP_KEYSCHED_OLD)
        return now_us < s->old_until_us;
    if (slot == GADPP_KEYSCHED_NEW)
        return now_us >= s->accept_from_us;
    return 0;
}

int gadpp_key_schedule_verify(const gadpp_key_schedule *s, int64_t now_us,
                              const gadpp_auth_key *old_key, const gadpp_auth_key *new_key,
                              const uint8_t *msg, size_t len, int *macs)
{
    const gadpp_auth_key *keys[2];
    int first = gadpp_key_schedule_signer(s, now_us), i, n = 0, rc = GADPP_ERR_AUTH;
    keys[GADPP_KEYSCHED_OLD] = old_key;
    keys[GADPP_KEYSCHED_NEW] = s ? new_key : NULL;
    if (!msg || len < GADPP_AUTH_MIN_MSG) {
        rc = GADPP_ERR_INVAL;
        goto out;
    }
    for (i = 0; i < 2; i++) {
        int slot = i == 0 ? first : 1 - first;
        if (!keys[slot] || !gadpp_key_schedule_accepts(s, slot, now_us))
            continue;
        n++;
        if (gadpp_auth_verify(keys[slot], msg, len) == 0) {
            rc = slot;
            break;
        }
    }
out:
    if (macs)
        *macs = n;
    return rc;
}
