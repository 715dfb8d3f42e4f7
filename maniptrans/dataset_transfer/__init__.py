"""Dataset-scale transfer: a sequence set split into deterministic shards (:mod:`.shards`), each sequence in its
own folder with an atomic status record and a lock (:mod:`.status`), transferred by :mod:`.runner` inside any Hydra
launcher's job, and merged by :mod:`.collect` into one DexManipNet dataset, a leaderboard and a summary.

Layout of ``stage.output_dir``::

    plan.json                      the sequence set, its shards and each sequence's category and length
    <sequence>/status.json         running | done (metrics, checkpoint, export) | failed (reason); atomic
    <sequence>/.lock               held (POSIX flock) by the job transferring the sequence
    <sequence>/checkpoints/        the residual's checkpoints (a rerun resumes from the newest)
    <sequence>/dexmanipnet/        the sequence's own export; table.md, tensorboard/, ...
    dexmanipnet/                   stage=collect: the merged dataset (manifest.json, sequences/)
    leaderboard.csv, summary.md    stage=collect: one row per sequence; Table-1 numbers per category, ...
    error_cdf.png, sr_by_category.png
"""
