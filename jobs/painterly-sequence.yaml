# A painterly sequence as an Open Job Description job (the job format of AWS Deadline Cloud):
# one step whose tasks each render a contiguous chunk of frames with `painterly animate`. A
# frame's bytes do not depend on which chunk renders it, so the chunks together are the same
# frames one process would write (tests/farm.rs checks it with `openjd run`).
#
#   openjd run jobs/painterly-sequence.yaml --step Render \
#       -p Scene=scenes/knot.toml -p Frames=0-47 -p ChunkSize=8 -p OutDir=frames
#
# Paths are substituted into a bash script between single quotes: keep them free of them.
specificationVersion: 'jobtemplate-2023-09'
extensions:
  - TASK_CHUNKING
name: painterly sequence
description: Renders a painterly turntable or animation, a chunk of frames per task.
parameterDefinitions:
  - name: Model
    type: STRING
    description: A model file (OBJ, glTF, GLB, USD); empty for the scene's own.
    default: ''
  - name: Scene
    type: STRING
    description: A scene file (TOML) or a built-in scene's name; empty for the default scene.
    default: ''
  - name: Frames
    type: STRING
    description: The frames to render, an OpenJD range expression such as 0-47 or 0-9,20-29.
    default: '0-47'
  - name: ChunkSize
    type: INT
    description: Frames per task.
    default: 8
    minValue: 1
  - name: OutDir
    type: PATH
    objectType: DIRECTORY
    dataFlow: OUT
    description: Where the frames go (frame-00000.png, ...); made if missing.
  - name: Painterly
    type: STRING
    description: The painterly program (on PATH on every worker, or its full path).
    default: painterly
  - name: ExtraArgs
    type: STRING
    description: Further painterly animate options, split on spaces (e.g. --width 640 --height 360).
    default: ''
steps:
  - name: Render
    parameterSpace:
      taskParameterDefinitions:
        - name: Frames
          type: CHUNK[INT]
          range: '{{Param.Frames}}'
          chunks:
            defaultTaskCount: '{{Param.ChunkSize}}'
            rangeConstraint: CONTIGUOUS
    script:
      actions:
        onRun:
          command: bash
          args: ['{{Task.File.Run}}']
      embeddedFiles:
        - name: Run
          type: TEXT
          data: |
            set -euo pipefail
            # A contiguous chunk is "first-last" or a lone frame; painterly takes first..end.
            chunk='{{Task.Param.Frames}}'
            first=${chunk%-*}
            last=${chunk#*-}
            args=(animate --frames "$first..$((last + 1))" --out '{{Param.OutDir}}')
            scene='{{Param.Scene}}'
            model='{{Param.Model}}'
            if [ -n "$scene" ]; then args+=(--scene "$scene"); fi
            if [ -n "$model" ]; then args+=(--model "$model"); fi
            # shellcheck disable=SC2206 # reason: the extra options are split on spaces
            extra=({{Param.ExtraArgs}})
            exec '{{Param.Painterly}}' "${args[@]}" "${extra[@]}"
