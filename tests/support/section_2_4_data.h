#pragma once
// The Section 2.4 data of Theorem 2.1 (printed (2.31) reactor, the ring of
// Fig. 2.1), shared by the Chapter 2 design tests.
#include "concord/design/theorem_2_1.h"
#include "concord/models/chemical_reactor.h"

namespace concord::design::testdata {

inline Theorem21Data Section24(double eps, double tau) {
  const models::LinearDelayModel m = models::PrintedReactorModel231();
  Theorem21Data d;
  d.A = m.A;
  d.Ad = m.A_d;
  d.B = m.B;
  d.D = m.D;
  d.M = PseudoInverseM(m.B);
  d.lambdas = {1.0, 4.0};  // the ring of Fig. 2.1: smallest and largest non-zero eigenvalues
  d.epsilon = eps;
  d.tau_max = tau;
  return d;
}

}  // namespace concord::design::testdata
