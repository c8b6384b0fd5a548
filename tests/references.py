"""Published reference values that several test modules check against (one place, cited once;
test modules import from here, never from each other)."""

#: Howland's gross K_T of a long isotropic strip with a central hole under tension, 2R/W = 0.1 ..
#: 0.5 (R. C. J. Howland, Phil. Trans. R. Soc. A 229 (1930) 49-86; three digits, as tabulated by
#: the cb-geo MPM documentation, user/validation/explicit/plate-hole/plate-hole.md; the 0.5 value
#: is Peterson's net K_tn = 2.16 times W / (W - 2R), and Roark's fit of Peterson's chart, K_tn =
#: 3 - 3.13 d + 3.66 d^2 - 1.53 d^3, gives 4.318 there)
HOWLAND = {0.1: 3.03, 0.2: 3.14, 0.3: 3.36, 0.4: 3.74, 0.5: 4.32}
#: the finite-width correction's accuracy in its isotropic limit (Heywood's), for 2R/W <= 0.5:
#: the largest |Heywood / Howland - 1| (tests/test_theory_hole.py; measured +0.07 / 0.00 /
#: -0.38 / -1.25 / -1.62 % at 2R/W = 0.1 .. 0.5), rounded up. Tan's paper states its accuracy
#: only qualitatively.
FWC_ACCURACY = 0.017
