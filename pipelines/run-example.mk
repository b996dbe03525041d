# The main job's two pipelines side by side under one jobserver (scripts/run-example.sh):
# the generated family's generative half and the bundled shapes, then the report of both.
# The family's stacks come first, on every core: its two trainings are the longest chain.
# Variables given on the command line (FULL=1, ...) reach every sub-make.
PIPE = $(MAKE) --no-print-directory -f Makefile.pipeline
# Every map's free rotation fixed by its Willmore moment frame (docs/stages/align.md).
FAMILY_WORK = work/family
FAMILY = WORK=$(FAMILY_WORK) DATASET=generated ALIGN_ROTATION=willmore

.PHONY: all family family-stacks bundled
all: family bundled
	+$(PIPE) all density interpolation REPORT_ALSO=$(FAMILY_WORK)

family-stacks:
	+$(PIPE) $(FAMILY) $(FAMILY_WORK)/stack/curvature.h5 $(FAMILY_WORK)/stack/coords.h5

family: family-stacks
	+$(PIPE) $(FAMILY) generate latent-interpolation clustering

bundled: family-stacks
	+$(PIPE) report-inputs density interpolation
