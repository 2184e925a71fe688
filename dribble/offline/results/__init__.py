"""`dribble results`: every results file re-made from a registry of targets, with provenance, machine-readable
headline figures and the paper side by side (registry.py, targets.py, campaign.py, headline.py, paper.py)."""
