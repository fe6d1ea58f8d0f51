// Layout of the CSC slot table of one two-particle interaction (particles a, b in {0: i, 1: j}); a bond has
// nw <= kMaxInternal internal variables w_0..w_{nw-1} (models/bond_law.hpp):
//   pair(a, b, c): slot of (first row of particle a, column c of particle b)   — rows of a follow contiguously
//   wcol(a, k):    slot of (first row of particle a, column w_k)
//   wrow(b, c):    slot of (row w_0, column c of particle b)                    — rows w_0..w_{nw-1} contiguous
//   wdiag(k):      slot of (w_k, w_k)
//   woff(q):       slot of the q-th off-diagonal entry of d(dw/dt)/dw of the bond's law (internalCouplings: the
//                  2x2 shear and bending blocks of elastic_plastic, the w1-w2 couplings of burgers); -1 otherwise
#pragma once
#include "models/bond_law.hpp"

namespace ibond {

constexpr int kMaxDofs = 12;
constexpr int kW = kMaxInternal;
constexpr int kSlotStride = 4 * kMaxDofs + 2 * kW + 2 * kMaxDofs + kW + kMaxInternalCouplings;
constexpr int slotPair(int a, int b, int c) { return (a * 2 + b) * kMaxDofs + c; }
constexpr int slotWCol(int a, int k) { return 4 * kMaxDofs + a * kW + k; }
constexpr int slotWRow(int b, int c) { return 4 * kMaxDofs + 2 * kW + b * kMaxDofs + c; }
constexpr int slotWDiag(int k) { return 4 * kMaxDofs + 2 * kW + 2 * kMaxDofs + k; }
constexpr int slotWOff(int q) { return 4 * kMaxDofs + 2 * kW + 2 * kMaxDofs + kW + q; }

}  // namespace ibond
