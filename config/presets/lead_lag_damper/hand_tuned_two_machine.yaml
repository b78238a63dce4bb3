source: "hand-tuned on two_machine_leadlag (docs/controllers.md, lead-lag section)"
notes: >-
  m_SR acts on Pe1 algebraically (dPe1/du = L3 = -3.3 pu per unit signed m_SR at
  phi_SR0 = 90 deg), so no phase lead is needed: both lead-lag stages are dropped
  (T1 = T2 = T3 = T4 = 0) and the gain is negative (a positive u along phi_SR0 lowers
  Pe1). Input w1 - w2 rejects the common-mode frequency drift of a system without an
  infinite bus. Sweep on the fault (first-swing minimum of delta12, deg):
  K = 0: -30.4 (undamped), -5: -26.1, -10: -23.2, -20: -19.7 with a slow overdamped
  tail; K = +5 diverges. K = -10 chosen: settles in about 3 s with |m_SR| <= 0.05.
K: -10.0
Tw: 3.0
TD: 0.01
T1: 0.0
T2: 0.0
T3: 0.0
T4: 0.0
input: w1-w2
