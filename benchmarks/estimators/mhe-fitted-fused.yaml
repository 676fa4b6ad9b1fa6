# The MHE with the fitted simplified MF (mhe-fitted.yaml) fused with the fender wetness sensor
# (docs/fusion.md, "Held-out scoring"): as mhe-fused.yaml, with the inner MHE that does not sit
# at the band's lower edge after the hold releases (docs/mhe.md, "Fitted simplified MF").
# Priors are mu_max (not lambda_mux) for the shipped tyres (mu_max = 1.3687 lambda_mux), at the
# lower part of each class's range (over-estimation is the unsafe side); set them for your tyres.
type: fused
name: mhe-fitted-fused
description: "mhe-fitted fused with the fender wetness sensor: a class change restarts the window at the class prior"
inner: mhe-fitted           # benchmarks/estimators/mhe-fitted.yaml
fusion:
  classifier: ../../data/wetness/fender.yaml
  prior: {dry: 1.3, damp: 1.1, wet: 0.85, ponding: 0.82}
  min_confidence: 0.9       # posterior a window needs to count (off dry: of water, any class)
  sigma: 0.2                # std of the prior
  confirm_windows: 2        # consecutive counting windows of a new class (25 ms apart)
  vote_windows: 8           # a change between water classes needs their majority (of 8 windows)
  min_prior_change: 0.1     # a change moving the prior by less than 10 % is no news (wet/ponding)
  # While the tyres are unexcited the class prior is the answer (restated at every confirming
  # window, status hold), until the filtered |a_x| / (g prior) reaches `below`; dry is not held
  # (a road that looks dry can be oily or sandy), nor is damp (its films span mu_max 0.90-1.27,
  # no single prior is within the band of all). below: 0 switches the hold off.
  hold: {below: 0.5, tau_s: 0.2, classes: {dry: false, damp: false, wet: true, ponding: true}}
