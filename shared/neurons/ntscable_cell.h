// A traced cell in ntscable's NEURON form (hoc whose geometry() procedure reads its own numbers back with
// fscan() and adds them with pt3dadd: Debian's /usr/share/nrn/demo/pyramid.nrn) as an SWC template cell,
// without NEURON, so that `brainforest build` places a real cell with no Python at run time (issue 18).  The
// SWC is the one tools/nrn_to_swc.py makes from NEURON's own sections (docs/formats.md "From NEURON"), point
// for point: every 3-D point (NEURON keeps them in single precision: rounded to float here too), chained in
// its section; a child section's first point hangs from the parent's 3-D point nearest (in arc length) to the
// connection; the root the soma's point nearest its middle, the soma's others in two chains to its ends;
// sections in NEURON's depth-first order (a parent's children latest connected first); types by name (soma 1,
// axon 2, apic 4, else 3), `apicalTree` (e.g. "dendrite_1") typed 4.  tests/native/test_ntscable_cell.cpp
// compares it with the converter's output on pyramid.nrn.
//
// Only ntscable's layout is read: `create soma, T1[N1], T2[N2], ...`; `soma connect Tk[0] (0), X` for each
// tree; the chkspine procedure's pt3dadd($1,$2,$3,abs($4)); then the numbers after "SOMA COORDINATES AND
// DIAMETERS:" (the soma's count and x y z d of each point), "NEURITE COORDINATES AND DIAMETERS:" (per tree in
// create order, per section: nseg, count, x y z d each) and "CONNECTIONS:" (per tree, per section 1..N-1: the
// parent section's index and the connection's x).  Anything else (another hoc program, a number missing or
// left over, a parent out of range or a cycle) is refused with one line "PATH: problem".
#pragma once

#include <string>
#include <string_view>

#include "core/result.h"
#include "neurons/swc.h"

namespace bf {

[[nodiscard]] Result<SwcFile> parseNtscableCell(std::string_view text, const std::string& path,
                                                const std::string& apicalTree);

}  // namespace bf
