"""`python -m slosh`: the `slosh` command."""

from .cli import main

raise SystemExit(main())
