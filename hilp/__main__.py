from hilp.cli import main

raise SystemExit(main())
