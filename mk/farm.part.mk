# farm.part.mk: `make test-farm` (GNU parallel recipes and a single-node Slurm job array) and
# `make bench-seq` (sequence throughput at 1080p against single-frame runs).
#
#   make test-farm      installs slurm-wlm and munge with apt-get if they are missing (as root),
#                       then runs tests/farm/test_parallel.sh and tests/farm/slurm_array.sh
#   make bench-seq      SEQ_FRAMES=8 SEQ_SIZE=1920x1080 SEQ_OPTS=: tests/bench/seqbench.sh

FARM_PKGS = slurm-wlm munge parallel
SEQ_FRAMES ?= 8
SEQ_SIZE ?= 1920x1080
SEQ_OPTS ?=

.PHONY: farm-deps bench-seq

farm-deps:
	@missing=$$(for p in $(FARM_PKGS); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	    echo "farm-deps: installing $$missing"; \
	    if [ "$$(id -u)" != 0 ]; then echo "farm-deps: need root: apt-get install $$missing" >&2; exit 2; fi; \
	    export DEBIAN_FRONTEND=noninteractive; \
	    apt-get update -qq && apt-get install -y -qq --no-install-recommends $$missing; \
	fi

test-farm: all farm-deps
	@pass=0; fail=0; skip=0; root=$$(pwd); \
	case "$(BUILD)" in /*) b="$(BUILD)";; *) b="$$root/$(BUILD)";; esac; \
	mkdir -p "$$b/tests/logs"; \
	for t in tests/farm/test_parallel.sh tests/farm/slurm_array.sh; do \
	    n=$$(basename $$t .sh); log="$$b/tests/logs/farm_$$n.log"; \
	    tmp=$$(mktemp -d "$${TMPDIR:-/tmp}/eawfarm.XXXXXX"); \
	    (cd "$$tmp" && ROOT="$$root" BUILD="$$b" TEST_TMP="$$tmp" timeout 600 sh "$$root/$$t") >"$$log" 2>&1; \
	    rc=$$?; rm -rf "$$tmp"; \
	    if [ $$rc -eq 0 ]; then pass=$$((pass+1)); echo "PASS farm/$$n"; \
	    elif [ $$rc -eq 77 ]; then skip=$$((skip+1)); echo "SKIP farm/$$n: $$(tail -n 1 $$log)"; \
	    else fail=$$((fail+1)); echo "FAIL farm/$$n (exit $$rc)"; tail -n 30 "$$log" | sed 's/^/    | /'; fi; \
	done; \
	echo; echo "$$pass passed, $$fail failed, $$skip skipped"; [ $$fail -eq 0 ]

bench-seq: all
	sh tests/bench/seqbench.sh $(BUILD) $(SEQ_FRAMES) $(SEQ_SIZE) "$(SEQ_OPTS)"
