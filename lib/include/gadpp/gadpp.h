/*
 * gadpp.h - the whole portable core: include this one header.
 */
#ifndef GADPP_H
#define GADPP_H

#include "real.h"
#include "error.h"
#include "rng.h"
#include "bezier.h"
#include "field.h"
#include "metrics.h"
#include "astar.h"
#include "auth.h"
#include "kdf.h"
#include "keysched.h"
#include "planner.h"
#include "version.h"

#endif /* GADPP_H */
