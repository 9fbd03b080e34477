# saltpipe's two commands (README):
#
#   make reproduce    the full reproduction (config/config.yaml); Snakemake arguments pass
#                     through ARGS, e.g.  make reproduce ARGS="--configfile config/ci.yaml"
#   make test         the tests
#
# make reproduce runs `saltpipe run` (saltpipe.launcher.run): it reads and validates the
# config the arguments name (--configfile, else config/config.yaml; --config over it) and
# stops with saltpipe's message, naming the file and line or the key, before Snakemake
# starts; a good config goes to `snakemake --cores $(CORES) $(ARGS)` unchanged. After a run
# killed by SIGKILL or a power loss, Snakemake refuses to start until its stale lock is
# removed: make reproduce ARGS=--unlock (it says so when it meets one).
#
# Both first set up the locked environment in .venv when it is missing or older than the
# lock file or pyproject.toml: CPython 3.11 (PYTHON), the exact packages of the lock file,
# each file checked by its hash, then saltpipe itself (editable, built with the locked
# setuptools: nothing else is downloaded).

PYTHON ?= python3.11
LOCK := requirements/lock-linux-x86_64-py311.txt
VENV := .venv
STAMP := $(VENV)/.saltpipe-installed
CORES ?= 2
ARGS ?=

.PHONY: reproduce test env

reproduce: $(STAMP)
	$(VENV)/bin/saltpipe run --cores $(CORES) $(ARGS)

test: $(STAMP)
	$(VENV)/bin/python -m pytest -n $(CORES) $(ARGS)

env: $(STAMP)

$(STAMP): $(LOCK) pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null || { \
	  echo "saltpipe needs CPython 3.11 with venv as '$(PYTHON)' (the lock file is for 3.11):"; \
	  echo "  Debian 12: apt install python3 python3-venv   (its python3 is 3.11)"; \
	  echo "  elsewhere: a 3.11 from your distribution, pyenv or uv, then make PYTHON=/path/to/python3.11"; \
	  exit 1; } >&2
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check --require-hashes -r $(LOCK)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)
