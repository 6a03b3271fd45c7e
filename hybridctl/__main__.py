"""``python -m hybridctl``."""

from hybridctl.cli import main

raise SystemExit(main())
