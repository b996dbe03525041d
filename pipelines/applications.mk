# The paper's applications as make targets, included by Makefile.pipeline (whose variables and
# stage_rule they use). Each adds its pictures to APP_PICTURES.<goal>, which the report shows.

.PHONY: density interpolation latent-interpolation clustering transformed transformed-run

# ---- remeshing by density scaling (paper Fig. "Remeshing") -------------------------------
# cvt --density-scale m (m times the points, h rescaled) for each m of DENSITY_SCALES, then
# the round trip; m = 1 is the round trip itself. On the limb-free shapes by default.
DENSITY_SCALES ?= 0.25 0.75 1 2
DENSITY_SHAPES ?= $(filter blobby mushroom,$(SHAPES))
density_scaled = $(filter-out 1,$(DENSITY_SCALES))
# $(call density_file,STAGE,SHAPE,M[,EXT]): STAGE's file of SHAPE at scale M (M = 1: the
# round trip's).
density_file = $(if $(filter 1,$(3)),$(WORK)/$(1)/$(2).$(or $(4),ply),$\
  $(WORK)/$(1)-density/$(2)-m$(3).$(or $(4),ply))
define density_rules
$(call shape_rule,cvt,cvt-density,$(1)-m$(2),$(call cvt.in,$(1)),$\
  $(call cvt.in,$(1)) --density-scale $(2))
$(call shape_rule,dirac-reconstruct,dirac-reconstruct-density,$(1)-m$(2),$\
  $(call density_file,cvt,$(1),$(2)),$(call density_file,cvt,$(1),$(2)))
$(call shape_rule,area-calibrate,area-calibrate-density,$(1)-m$(2),$\
  $(call density_file,dirac-reconstruct,$(1),$(2)),$(call density_file,dirac-reconstruct,$(1),$(2)))
$(call shape_rule,evaluate,evaluate-density,$(1)-m$(2),$\
  $(WORK)/remesh/$(1).ply $(call density_file,area-calibrate,$(1),$(2)),$\
  $(WORK)/remesh/$(1).ply $(call density_file,area-calibrate,$(1),$(2)),json)
endef
$(foreach s,$(DENSITY_SHAPES),$(foreach m,$(density_scaled),$\
  $(eval $(call density_rules,$(s),$(m)))))
density_meshes = $(WORK)/remesh/$(1).ply \
  $(foreach m,$(DENSITY_SCALES),$(call density_file,area-calibrate,$(1),$(m)))
density_captions = $(1) input$(foreach m,$(DENSITY_SCALES),$$(comma)m = $(m))
$(foreach s,$(DENSITY_SHAPES),$(eval $(call stage_rule,render,$(WORK)/render/$(s).density.png,$\
  $(call density_meshes,$(s)),$(call density_meshes,$(s)) --align-to $(WORK)/remesh/$(s).ply $\
  --captions "$(call density_captions,$(s))")))
density: $(DENSITY_SHAPES:%=$(WORK)/render/%.density.png) $\
  $(foreach s,$(DENSITY_SHAPES),$(foreach m,$(DENSITY_SCALES),$\
    $(call density_file,evaluate,$(s),$(m),json)))
# What the report reads of it.
DENSITY_REPORT_FILES := $(DENSITY_SHAPES:%=$(WORK)/render/%.density.png) $\
  $(foreach s,$(DENSITY_SHAPES),$(foreach m,$(density_scaled),$\
    $(WORK)/evaluate-density/$(s)-m$(m).json))

# ---- interpolation in representation space (paper Fig. "interpolation") -----------------
# Two shapes aligned by three landmarks each (align --mode landmarks, LANDMARKS/NAME.json),
# rasterized, blended at INTERP_STEPS values of t (interpolate), each blend rebuilt
# (cvt -> dirac-reconstruct -> area-calibrate); a contact sheet aligned to the first shape.
INTERP_PAIR ?= cow bull
INTERP_STEPS ?= 5
LANDMARKS ?= examples/landmarks
INTERP_A := $(word 1,$(INTERP_PAIR))
INTERP_B := $(word 2,$(INTERP_PAIR))
INTERP_TAG := blend-$(INTERP_A)-$(INTERP_B)
INTERP_OUT := $(WORK)/interpolate/$(INTERP_TAG)
BLEND_IDS := $(shell seq -f 'blend_%03g' 0 $$(($(INTERP_STEPS) - 1)))
INTERP_TENSORS := $(INTERP_PAIR:%=$(WORK)/rasterize-landmarks/%.h5)
landmarks_of = $(abspath $(LANDMARKS)/$(1).json)
# (not align.in: a landmark alignment registers to no reference)
define landmark_rules
$(call shape_rule,align,align-landmarks,$(1),$\
  $(WORK)/conformal-map/$(1).ply $(WORK)/remesh/$(1).ply $(call landmarks_of,$(1)),$\
  $(WORK)/conformal-map/$(1).ply --surface $(WORK)/remesh/$(1).ply --mode landmarks $\
  --landmarks $(call landmarks_of,$(1)))
$(call shape_rule,rasterize-to-icosphere,rasterize-landmarks,$(1),$\
  $(WORK)/remesh/$(1).ply $(WORK)/align-landmarks/$(1).ply,$\
  $(WORK)/remesh/$(1).ply $(WORK)/align-landmarks/$(1).ply,h5)
endef
interp_meshes = $(WORK)/remesh/$(INTERP_A).ply $\
  $(BLEND_IDS:%=$(WORK)/area-calibrate/samples-$(INTERP_TAG)/%.ply) $(WORK)/remesh/$(INTERP_B).ply
# The sheet: the first input, the blends t = 0 ... 1, the second input.
blend_t = BEGIN { for (i = 0; i < n; i++) { v = sprintf("%.3f", i / (n - 1)); sub(/0+$$/, "", v); \
  sub(/\.$$/, ".0", v); printf ",t = %s", v } }
BLEND_CAPTIONS := $(INTERP_A) input$(shell awk -v n=$(INTERP_STEPS) '$(blend_t)')$(comma)$\
  $(INTERP_B) input
APP_PICTURES.interpolation := $(WORK)/render/interpolation.png
ifeq ($(words $(INTERP_PAIR))$(filter-out $(SHAPES),$(INTERP_PAIR)),2)
$(foreach s,$(sort $(INTERP_PAIR)),$(eval $(call landmark_rules,$(s))))
$(eval $(call stage_rule,interpolate,$(INTERP_OUT)/blends.json,$\
  $(INTERP_TENSORS),$(INTERP_TENSORS),$\
  --steps $(INTERP_STEPS),$(BLEND_IDS:%=$(INTERP_OUT)/%.h5)))
$(foreach i,$(BLEND_IDS),$(eval $(call generate_rule,$(INTERP_TAG),$(i),$(INTERP_OUT)/$(i).h5)))
$(eval $(call stage_rule,render,$(WORK)/render/interpolation.png,$(interp_meshes),$\
  $(interp_meshes) --align-to $(WORK)/remesh/$(INTERP_A).ply --captions "$$(BLEND_CAPTIONS)"))
interpolation: $(WORK)/render/interpolation.png
else
# (clean still removes what an earlier run with a valid pair wrote)
OUTPUT_DIRS += align-landmarks rasterize-landmarks interpolate
interpolation:
	@echo "interpolation: INTERP_PAIR='$(INTERP_PAIR)' must name two shapes of DATASET=$(DATASET)" >&2
	@exit 2
endif

# ---- latent interpolation (paper Fig. "latent space interpolation") ----------------------
# The curvature model's codes of three shapes mixed linearly and bilinearly (LATENT_STEPS per
# edge, corners included), each mix through cvt -> dirac-reconstruct -> area-calibrate, on a
# triangle-shaped sheet. Default shapes: the first of each of the first three classes (a
# class is the name less its trailing digits, '_' and '-').
LATENT_STEPS ?= 4
first_of_classes = { c = $$0; sub(/[0-9_-]+$$/, "", c); if (c == "") c = $$0; \
  if (!(c in seen)) { seen[c] = 1; if (++k <= 3) print } }
ifndef LATENT_SHAPES
LATENT_SHAPES := $(shell printf '%s\n' $(SHAPES) | awk '$(first_of_classes)')
endif
mixes = BEGIN { for (i = 0; i <= K; i++) for (j = 0; j <= K - i; j++) \
  printf "interp_%d_%d_%d ", K - i - j, i, j }
INTERP_IDS := $(shell awk -v K=$$(($(LATENT_STEPS) - 1)) '$(mixes)')
INTERP_DIR := $(WORK)/sample/curvature-interp
LATENT_INPUTS := $(LATENT_SHAPES:%=$(WORK)/rasterize-to-icosphere/%.h5)
$(eval $(call stage_rule,sample,$(INTERP_DIR)/samples.json,$\
  $(WORK)/train-vae/curvature/model.pt $(LATENT_INPUTS),$(WORK)/train-vae/curvature,$\
  --mode interpolate --steps $(LATENT_STEPS) --inputs $(LATENT_INPUTS),$\
  $(INTERP_IDS:%=$(INTERP_DIR)/%.h5)))
$(foreach i,$(INTERP_IDS),$(eval $(call generate_rule,curvature-interp,$(i))))
# Captions: the shape at each corner, the mix (weights times LATENT_STEPS - 1) elsewhere.
corner = $(if $(filter 00,$(word $(2),$(1))$(word $(3),$(1))),$(word $(4),$(LATENT_SHAPES)))
interp_caption = $(or $(call corner,$(1),2,3,1),$(call corner,$(1),1,3,2),$\
  $(call corner,$(1),1,2,3),$\
  $(subst $(space),:,$(1)))
INTERP_CAPTIONS := $(subst $(space),$(comma),$(foreach i,$(INTERP_IDS),$\
  $(call interp_caption,$(subst _, ,$(patsubst interp_%,%,$(i))))))
LATENT_MESHES := $(INTERP_IDS:%=$(WORK)/area-calibrate/samples-curvature-interp/%.ply)
$(eval $(call stage_rule,render,$(WORK)/render/latent-interpolation.png,$(LATENT_MESHES),$\
  $(LATENT_MESHES) --captions "$$(INTERP_CAPTIONS)",--layout triangle))
APP_PICTURES.latent-interpolation := $(WORK)/render/latent-interpolation.png
latent-interpolation: $(APP_PICTURES.latent-interpolation)

# ---- latent clustering (paper Fig. "latent space visualization") -------------------------
# Every shape of the stack encoded by each model of CLUSTER_MODELS, the means projected to
# their two principal components, one colour per class (CLASSES: a JSON map, default the
# name less its trailing digits), panels side by side with silhouette scores.
CLASSES ?=
model_caption = $(if $(filter coords,$(1)),coordinate VAE,$(1) VAE)
$(foreach m,$(CLUSTER_MODELS),$(eval $(call stage_rule,sample,$\
  $(WORK)/sample/$(m)-encode/samples.json,$\
  $(WORK)/train-vae/$(m)/model.pt $(WORK)/stack/$(m).h5,$(WORK)/train-vae/$(m),$\
  --mode encode --inputs $(WORK)/stack/$(m).h5,$(WORK)/sample/$(m)-encode/latent.h5)))
CODES := $(CLUSTER_MODELS:%=$(WORK)/sample/%-encode/latent.h5)
CLUSTER_CAPTIONS := $(subst ~,$(space),$(subst $(space),$(comma),$\
  $(foreach m,$(CLUSTER_MODELS),$(subst $(space),~,$(call model_caption,$(m))))))
$(eval $(call stage_rule,render,$(WORK)/render/latent-clusters.png,$\
  $(CODES) $(if $(CLASSES),$(abspath $(CLASSES))),$\
  --latent $(CODES) $(if $(CLASSES),--classes $(abspath $(CLASSES))) $\
  --captions "$$(CLUSTER_CAPTIONS)"))
APP_PICTURES.clustering := $(WORK)/render/latent-clusters.png
clustering: $(APP_PICTURES.clustering)

# ---- transformed copies (paper Fig. "autoencoder for transformed cars") -----------------
# TRANSFORM_COUNT copies of TRANSFORM_SOURCE under random rotation, translation and scale
# (pipelines/transformed_copies.py) form their own dataset in TRANSFORM_WORK, run by a
# nested make with the parameter overlay TRANSFORM_PARAMS: every copy's rotation registered
# to TRANSFORM_REFERENCE's (the first copy; empty: left as canonical alignment leaves it, or
# fixed by ALIGN_ROTATION), the last TRANSFORM_VAL copies held out; the curvature VAE and the
# coordinate VAE trained on the others; each held-out copy encoded, decoded and rebuilt, and
# compared with its input by evaluate (CD-L1 after centring, scaling and rigid alignment:
# the paper's CP̄); transformed-summary.json and a sheet of a few predictions.
TRANSFORM_SOURCE ?= blobby
TRANSFORM_COUNT ?= 1000
TRANSFORM_VAL ?= 100
TRANSFORM_SEED ?= 0
TRANSFORM_WORK ?= $(WORK)/transformed
TRANSFORM_PARAMS ?= pipelines/params-transformed
TRANSFORM_REFERENCE ?= copy_0000
TRANSFORM_MODELS := curvature coords
CLEAN_FILES += $(TRANSFORM_WORK) $(WORK)/transformed-summary.json
ifeq ($(TRANSFORMED_RUN),)
transformed:
	@mkdir -p $(TRANSFORM_WORK)
	@python3 pipelines/transformed_copies.py $(call raw_of,$(TRANSFORM_SOURCE)) \
	  $(TRANSFORM_WORK)/copies --count $(TRANSFORM_COUNT) --seed $(TRANSFORM_SEED)
	@$(MAKE) -s --no-print-directory -f $(firstword $(MAKEFILE_LIST)) TRANSFORMED_RUN=1 \
	  DATASET=$(abspath $(TRANSFORM_WORK)/copies) WORK=$(TRANSFORM_WORK) \
	  PARAMS_OVERLAY=$(TRANSFORM_PARAMS) ALIGN_REFERENCE=$(TRANSFORM_REFERENCE) \
	  TRANSFORM_VAL=$(TRANSFORM_VAL) transformed-run
else
first_val := $(shell echo $$(( $(words $(SHAPES)) - $(TRANSFORM_VAL) + 1 )))
VAL_COPIES := $(wordlist $(first_val),$(words $(SHAPES)),$(SHAPES))
TRAIN_COPIES := $(filter-out $(VAL_COPIES),$(SHAPES))
# $(1) = channel set: stacks of the training and the held-out copies, the model, the
# held-out copies encoded and decoded, rebuilt and evaluated.
define transformed_rules
$(call stage_rule,stack,$(WORK)/stack/$(1)-train.h5,$(call tensors_of,$(1),$(TRAIN_COPIES)),$\
  $(call tensors_of,$(1),$(TRAIN_COPIES)))
$(call stage_rule,stack,$(WORK)/stack/$(1)-val.h5,$(call tensors_of,$(1),$(VAL_COPIES)),$\
  $(call tensors_of,$(1),$(VAL_COPIES)))
$(call stage_rule,train-vae,$(WORK)/train-vae/$(1)-train/model.pt,$(WORK)/stack/$(1)-train.h5,$\
  $(WORK)/stack/$(1)-train.h5)
$(call stage_rule,sample,$(WORK)/sample/$(1)-val/samples.json,$\
  $(WORK)/train-vae/$(1)-train/model.pt $(WORK)/stack/$(1)-val.h5,$(WORK)/train-vae/$(1)-train,$\
  --mode reconstruct --inputs $(WORK)/stack/$(1)-val.h5,$\
  $(VAL_COPIES:%=$(WORK)/sample/$(1)-val/%.h5))
$(foreach c,$(VAL_COPIES),$(eval $(call generate_rule,$(1)-val,$(c)))$\
  $(eval $(call shape_rule,evaluate,evaluate/samples-$(1)-val,$(c),$\
    $(WORK)/remesh/$(c).ply $(WORK)/area-calibrate/samples-$(1)-val/$(c).ply,$\
    $(WORK)/remesh/$(c).ply $(WORK)/area-calibrate/samples-$(1)-val/$(c).ply,json)))
endef
$(foreach m,$(TRANSFORM_MODELS),$(eval $(call transformed_rules,$(m))))
TRANSFORM_EVALS := $(foreach m,$(TRANSFORM_MODELS),$\
  $(VAL_COPIES:%=$(WORK)/evaluate/samples-$(m)-val/%.json))
$(WORK)/transformed-summary.json: $(TRANSFORM_EVALS:%=$(call stamp,%)) \
  pipelines/transformed_summary.py
	@python3 pipelines/transformed_summary.py --work $(WORK) --models $(TRANSFORM_MODELS) -o $@ \
	  $(VAL_COPIES)
	@echo "[transformed] $@"; echo "ok [transformed] summary" >>"$(run_log)"
# A few held-out copies: input, curvature VAE, coordinate VAE (one column each).
SHEET_COPIES := $(wordlist 1,4,$(VAL_COPIES))
SHEET_DIRS := remesh area-calibrate/samples-curvature-val area-calibrate/samples-coords-val
SHEET_MESHES := $(foreach m,$(SHEET_DIRS),$\
  $(SHEET_COPIES:%=$(WORK)/$(m)/%.ply))
SHEET_CAPTIONS := $(subst $(space),$(comma),$\
  $(foreach m,input curvature-VAE coordinate-VAE,$(SHEET_COPIES:%=%-$(m))))
$(eval $(call stage_rule,render,$(WORK)/render/transformed.png,$(SHEET_MESHES),$(SHEET_MESHES) $\
  --align-to $(WORK)/remesh/$(firstword $(SHAPES)).ply --columns $(words $(SHEET_COPIES)) $\
  --captions "$$(SHEET_CAPTIONS)",--color none))
transformed-run: $(WORK)/transformed-summary.json $(WORK)/render/transformed.png
endif
