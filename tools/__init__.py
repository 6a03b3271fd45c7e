"""Developer tools of hybridctl: the soundness corpus of the verifier.

* :mod:`tools.plans` -- a seeded generator of random valid trajectory plans;
* :mod:`tools.oracle` -- an independent check of one plan in simulation
  (it never imports :mod:`verify`);
* :mod:`tools.soundness` -- ``python -m tools.soundness``: the verifier and
  the oracle over a corpus, with the counts of contradictions, crashes,
  schedule mismatches and non-monotone fixes.
"""
