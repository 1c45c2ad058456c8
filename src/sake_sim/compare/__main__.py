from sake_sim.compare.cli import main

raise SystemExit(main())
