"""Studies built on runs: the open-loop plant cross-check, the side-by-side comparison."""
