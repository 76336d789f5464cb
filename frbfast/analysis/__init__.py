"""Run-up analysis: waterfalls and order spectra (:mod:`.spectra`), whirl tracking and jumps
(:mod:`.tracking`), and the summary of a run (:mod:`.summary`). Reads results, never the model."""
