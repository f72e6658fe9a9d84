# Two commands for a fresh machine:
#   make run    set up .venv (when missing or stale) and run the Fig. 4 scenario end to end
#   make test   set up .venv (when missing or stale) and run the test suite
# Set-up also installs the Debian packages headless 3D rendering needs (as root) and compiles
# the numba kernels into their cache (python -m swarm_mj.precompile), so that no first trial
# waits for the compiler.
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
EXPERIMENT ?= experiments/fig4_creature.toml

.PHONY: run test docs lint bench fingerprint paper-check campaigns resilience-check screenshots morph-check scaling-check move-check controllers-check clean-venv

$(STAMP): pyproject.toml scripts/install-render-deps.sh
	bash scripts/install-render-deps.sh
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[dev]'
	$(VENV)/bin/python -m swarm_mj.precompile
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/swarm-mj run $(EXPERIMENT) --out runs/$(notdir $(basename $(EXPERIMENT))) \
	  --rerun save --video runs/$(notdir $(basename $(EXPERIMENT)))/video.mp4

# The manual (mkdocs.yml): built offline into site/, warnings as errors, so a broken link or
# a stale reference fails `make test` too
MKDOCS := NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true $(VENV)/bin/mkdocs
docs: $(STAMP)
	$(MKDOCS) build --strict

test: $(STAMP)
	$(MKDOCS) build --strict --quiet
	$(VENV)/bin/python -m pytest

lint: $(STAMP)
	$(VENV)/bin/ruff check swarm_mj tests scripts

bench: $(STAMP)
	$(VENV)/bin/swarm-mj bench

# One sha256 per fixed case of the whole state after every tick: run before and after a
# change that claims to keep results bit-identical, and compare the lines
fingerprint: $(STAMP)
	$(VENV)/bin/swarm-mj fingerprint

# The paper's scenarios over seeds 0-19, with their success counts and t_complete_s stats
paper-check: $(STAMP)
	for e in fig4_creature fig5_creature fig5h_chain9 fig5i_t3p6; do \
	  $(VENV)/bin/swarm-mj sweep experiments/$$e.toml --seeds 0-19 --workers 2 --require 19 || exit 1; \
	done
	for e in fig4_creature fig5_creature fig5h_chain9 fig5i_t3p6; do \
	  $(VENV)/bin/swarm-mj sweep experiments/$$e.toml --fidelity wheeled --seeds 0-19 \
	    --workers 2 --require 18 --out runs/$$e/sweep-wheeled || exit 1; \
	done

# Scaling (docs/settling.md): chains and creatures of 9 to 151 robots in flocks of about
# twice their size, settling options on, 20 seeds each (experiments/sweeps/scaling.toml;
# hours of CPU: set WORKERS to the cores you have), with its report
WORKERS ?= 2
scaling-check: $(STAMP)
	$(VENV)/bin/swarm-mj sweep experiments/sweeps/scaling.toml --workers $(WORKERS) --require 18 \
	  --out runs/campaigns/scaling

# The morphology library's mobile experiments over seeds 0-19 (docs/genome.md)
MORPHS ?= ring star binary_tree ladder footed_creature comb
morph-check: $(STAMP)
	for m in $(MORPHS); do \
	  $(VENV)/bin/swarm-mj sweep experiments/morph_$$m.toml --seeds 0-19 --workers 2 \
	    --require 18 --out runs/morph/$$m || exit 1; \
	done

# Locomotion (docs/locomotion.md): the creature travels 3 m (>= 18/20 planar); a box is
# pushed into its goal zone (>= 16/20 planar, >= 14/20 wheeled)
move-check: $(STAMP)
	$(VENV)/bin/swarm-mj sweep experiments/move_creature.toml --seeds 0-19 --workers 2 \
	  --require 18 --out runs/move/move_creature || exit 1
	$(VENV)/bin/swarm-mj sweep experiments/push_box.toml --seeds 0-19 --workers 2 \
	  --require 16 --out runs/move/push_box_planar || exit 1
	$(VENV)/bin/swarm-mj sweep experiments/push_box.toml --fidelity wheeled --seeds 0-19 \
	  --workers 2 --require 14 --out runs/move/push_box_wheeled || exit 1

# The shipped campaigns (experiments/sweeps/), each into runs/campaigns/<name>/ with its report
CAMPAIGNS ?= ablation flock_size springs loss_latency
campaigns: $(STAMP)
	for s in $(CAMPAIGNS); do \
	  $(VENV)/bin/swarm-mj sweep experiments/sweeps/$$s.toml --out runs/campaigns/$$s || exit 1; \
	done

# Resilience over seeds 0-19 (docs/resilience.md): the Fig. 5 creature regrows after 2
# robots of its structure die at t = 60 s; Fig. 5 and Fig. 4 grow with 20 % message loss;
# the Fig. 5 creature under the physical set-up's conditions
RESILIENCE_OUT ?= runs/resilience
resilience-check: $(STAMP)
	$(VENV)/bin/swarm-mj sweep experiments/fig5_creature.toml --seeds 0-19 --workers 2 --require 18 \
	  --out $(RESILIENCE_OUT)/fig5_kill2 --set faults.kill_count=2 --set faults.kill_time=60 \
	  --set repair.timeout=3
	$(VENV)/bin/swarm-mj sweep experiments/fig5_creature.toml --seeds 0-19 --workers 2 --require 18 \
	  --out $(RESILIENCE_OUT)/fig5_loss20 --set medium.loss=0.2
	$(VENV)/bin/swarm-mj sweep experiments/fig4_creature.toml --seeds 0-19 --workers 2 --require 18 \
	  --out $(RESILIENCE_OUT)/fig4_loss20 --set medium.loss=0.2
	$(VENV)/bin/swarm-mj sweep experiments/fig5_physical.toml --seeds 0-19 --workers 2 --require 18 \
	  --out $(RESILIENCE_OUT)/fig5_physical

# Screenshots of the viewers into docs/images/ (needs: apt-get install xvfb
# mesa-vulkan-drivers chromium; see docs/observe.md)
screenshots: $(STAMP)
	scripts/screenshots.sh

clean-venv:
	rm -rf $(VENV)

# The example controller plugins (swarm_mj/plugins/), 20 seeds each, against their
# thresholds (swarm_mj/plugins/checks.py; docs/controllers.md); SEEDS=100-119 for others
SEEDS ?= 0-19
controllers-check: $(STAMP)
	$(VENV)/bin/python scripts/controllers_check.py --seeds $(SEEDS)

# the shipped tuning studies' --quick budgets, one after another (docs/tuning.md)
.PHONY: tune-check
tune-check: $(STAMP)
	for s in paper_beta_delta paper_alpha_gamma open_bodies push_wheeled physical_timeline; do \
	  $(VENV)/bin/swarm-mj tune experiments/studies/$$s.toml --quick --quiet \
	    --out runs/tune/$${s}_quick || exit 1; done
