/*
 * version.h - which libgadpp a program runs with, and how it was built.
 *
 * The macros (GADPP_VERSION_MAJOR, _MINOR, _PATCH, GADPP_VERSION_STRING,
 * GADPP_CONFIG_DOUBLE, GADPP_CONFIG_PLAN_MAX_CTRL) come from the generated
 * gadpp/config.h and say what the program was compiled against; the
 * functions below say what it linked, so a program loading libgadpp.so
 * can compare the two.
 */
#ifndef GADPP_VERSION_H
#define GADPP_VERSION_H

#include <stddef.h>
#include <gadpp/config.h>

#ifdef __cplusplus
extern "C" {
#endif

/// The library's version, "MAJOR.MINOR.PATCH" (static string, never NULL).
/// Reentrant.
const char *gadpp_version(void);

/// The library's version as MAJOR * 10000 + MINOR * 100 + PATCH. Reentrant.
int gadpp_version_number(void);

/// sizeof(gadpp_real) and sizeof(gadpp_plan_result) as the library was
/// compiled: equal to the program's own sizeof whenever the link guard of
/// gadpp/config.h let it link. Reentrant.
size_t gadpp_config_real_size(void);
size_t gadpp_config_result_size(void);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_VERSION_H */
