import sys

from riser_cosim.sweep import main

sys.exit(main())
