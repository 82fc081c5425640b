/* keygen.c - gadpp-keygen OUT: writes a new per-deployment message key
 * (32 bytes from /dev/urandom, mode 0600; see gadpp_host/keyfile.h). Give
 * the same file to the cluster heads, the base station and the robot with
 * --key OUT or GADPP_KEY_FILE=OUT. */
#include <stdio.h>
#include <string.h>

#include <gadpp_host/keyfile.h>

int main(int argc, char **argv)
{
    char err[512];
    if (argc != 2 || argv[1][0] == '-') {
        fprintf(stderr, "usage: gadpp-keygen OUT\n"
                        "  writes a new 32-byte key file OUT (mode 0600); OUT must not exist\n");
        return 2;
    }
    if (gadpp_keyfile_create(argv[1], err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: %s\n", err);
        return 1;
    }
    return 0;
}
