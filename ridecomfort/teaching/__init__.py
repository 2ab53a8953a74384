"""Teaching output: self-contained HTML pages of the induction walk and of a vehicle's
explanation (:mod:`ridecomfort.teaching.html`)."""
