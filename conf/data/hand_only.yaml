# Synthetic hand-only motion for imitator pre-training (both sides through mirroring).
defaults:
  - synthetic_schema
  - _self_

kind: hand_only
num_sequences: 32
seconds: 4.0
sides: [right, left]
