openapi: "3.1.0"
info:
  title: facestim
  version: "1.3.0"
  description: "Line-drawing faces of neutral, happiness, sadness, anger, disgust, fear and surprise at any intensity, from facial anthropometry, FACS action units and an AND-OR graph grammar. Every image is named by a key (its strong ETag): the same parameters give the same bytes in every process. Unknown or repeated query parameters are refused, and every error is an RFC 9457 problem document. Every response carries an X-Request-ID: the caller's own (1-128 letters, digits and -._:) or a new random one."
paths:
  /v1/faces:
    get:
      operationId: v1_faces
      summary: A face
      tags:
      - faces
      description: "Cached for a year (immutable). format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/svg+xml:
              schema:
                type: string
            image/png:
              schema:
                type: string
                format: binary
            application/json:
              schema:
                $ref: "#/components/schemas/FaceManifest"
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/faces.svg:
    get:
      operationId: v1_faces_svg
      summary: A face as SVG
      tags:
      - faces
      description: "Cached for a year (immutable). format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph. The path fixes format=svg; a format parameter must agree."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/svg+xml:
              schema:
                type: string
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/faces.png:
    get:
      operationId: v1_faces_png
      summary: A face as PNG
      tags:
      - faces
      description: "Cached for a year (immutable). format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph. The path fixes format=png; a format parameter must agree."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/png:
              schema:
                type: string
                format: binary
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/faces.json:
    get:
      operationId: v1_faces_json
      summary: A face as JSON
      tags:
      - faces
      description: "Cached for a year (immutable). format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph. The path fixes format=json; a format parameter must agree."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/FaceManifest"
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /faces:
    get:
      operationId: faces
      summary: A face
      tags:
      - faces
      description: "Un-versioned alias of /v1/faces with a shorter cache lifetime. format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/svg+xml:
              schema:
                type: string
            image/png:
              schema:
                type: string
                format: binary
            application/json:
              schema:
                $ref: "#/components/schemas/FaceManifest"
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /faces.svg:
    get:
      operationId: faces_svg
      summary: A face as SVG
      tags:
      - faces
      description: "Un-versioned alias of /v1/faces with a shorter cache lifetime. format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph. The path fixes format=svg; a format parameter must agree."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/svg+xml:
              schema:
                type: string
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /faces.png:
    get:
      operationId: faces_png
      summary: A face as PNG
      tags:
      - faces
      description: "Un-versioned alias of /v1/faces with a shorter cache lifetime. format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph. The path fixes format=png; a format parameter must agree."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/png:
              schema:
                type: string
                format: binary
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /faces.json:
    get:
      operationId: faces_json
      summary: A face as JSON
      tags:
      - faces
      description: "Un-versioned alias of /v1/faces with a shorter cache lifetime. format=json is the manifest: parameters, versions, action units, landmarks, Bezier curves and the parse graph. The path fixes format=json; a format parameter must agree."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/format"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/FaceManifest"
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/transitions:
    get:
      operationId: transitions
      summary: The frames of a transition through neutral
      tags:
      - faces
      parameters:
      - $ref: "#/components/parameters/from"
      - $ref: "#/components/parameters/to"
      - $ref: "#/components/parameters/steps"
      - $ref: "#/components/parameters/transition_format"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      responses:
        "200":
          description: The frames of a transition through neutral
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Transition"
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "304":
          description: Not modified
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/animations:
    get:
      operationId: animations
      summary: "An expression's onset, apex and offset, or a transition"
      tags:
      - faces
      description: "An expression (emotion, blend or aus) rises, holds at its apex and falls back; with from and to, a transition goes from one emotion through neutral to the other and holds it. Every frame is the face at its /v1/faces URL. format: svg (animated SVG, SMIL), apng, webp, gif, sheet (a sprite-sheet PNG), atlas (its TexturePacker JSON-hash atlas) or json (the frame list: time, phase, action units and face URL of every frame). Cached for a year (immutable)."
      parameters:
      - $ref: "#/components/parameters/emotion"
      - $ref: "#/components/parameters/aus"
      - $ref: "#/components/parameters/blend"
      - $ref: "#/components/parameters/variant"
      - $ref: "#/components/parameters/intensity"
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      - name: from
        in: query
        required: false
        description: "neutral, happiness, sadness, anger, disgust, fear, surprise (or a synonym such as happy, angry, afraid)"
        schema:
          type: string
          minLength: 1
          maxLength: 32
          examples:
          - anger
      - name: to
        in: query
        required: false
        description: "neutral, happiness, sadness, anger, disgust, fear, surprise (or a synonym such as happy, angry, afraid)"
        schema:
          type: string
          minLength: 1
          maxLength: 32
          examples:
          - happiness
      - name: duration
        in: query
        required: false
        description: a number of seconds 0.1..30
        schema:
          type: number
          minimum: 0.1
          maximum: 30.0
          default: 2.0
      - name: easing
        in: query
        required: false
        description: "linear, ease-in-out, facs"
        schema:
          type: string
          enum:
          - linear
          - ease-in-out
          - facs
          default: facs
      - name: hold
        in: query
        required: false
        description: "seconds at the apex, 0..duration (default: 45% of the duration for facs, else 0)"
        schema:
          type: number
          minimum: 0
          maximum: 30.0
      - name: fps
        in: query
        required: false
        description: "an integer 1..60 (frames per second; at most 50 for gif)"
        schema:
          type: integer
          minimum: 1
          maximum: 60
          default: 25
      - name: loop
        in: query
        required: false
        description: "true or false (default: true for an expression, false for a transition or a series)"
        schema:
          type: string
          enum:
          - "true"
          - "false"
          - "1"
          - "0"
      - name: format
        in: query
        required: false
        description: "svg, apng, webp, gif, sheet, atlas, json"
        schema:
          type: string
          enum:
          - svg
          - apng
          - webp
          - gif
          - sheet
          - atlas
          - json
          default: svg
      responses:
        "200":
          description: The animation
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/svg+xml:
              schema:
                type: string
            image/apng:
              schema:
                type: string
                format: binary
            image/webp:
              schema:
                type: string
                format: binary
            image/gif:
              schema:
                type: string
                format: binary
            image/png:
              schema:
                type: string
                format: binary
            application/json:
              schema:
                anyOf:
                - $ref: "#/components/schemas/Animation"
                - $ref: "#/components/schemas/SpriteAtlas"
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
        "422":
          $ref: "#/components/responses/Problem422"
    post:
      operationId: animations_from_series
      summary: A face driven by an action-unit time series
      tags:
      - faces
      description: "The body is OpenFace 2 output (CSV), py-feat Fex output (CSV; give source_fps), or the long form: a CSV of time,au,intensity or a JSON array of {time, au, intensity} (seconds, unit, 0-1). It is resampled at fps; units the model does not draw are listed in the Facestim-Ignored-Units header and in the frame list. format: svg (animated SVG, SMIL), apng, webp, gif, sheet (a sprite-sheet PNG), atlas (its TexturePacker JSON-hash atlas) or json (the frame list: time, phase, action units and face URL of every frame)."
      parameters:
      - $ref: "#/components/parameters/seed"
      - $ref: "#/components/parameters/population"
      - $ref: "#/components/parameters/asymmetry"
      - $ref: "#/components/parameters/age"
      - $ref: "#/components/parameters/ruleset"
      - $ref: "#/components/parameters/size"
      - $ref: "#/components/parameters/stroke"
      - $ref: "#/components/parameters/background"
      - $ref: "#/components/parameters/line_width"
      - $ref: "#/components/parameters/padding"
      - $ref: "#/components/parameters/crop"
      - name: fps
        in: query
        required: false
        description: "an integer 1..60 (frames per second; at most 50 for gif)"
        schema:
          type: integer
          minimum: 1
          maximum: 60
          default: 25
      - name: loop
        in: query
        required: false
        description: "true or false (default: true for an expression, false for a transition or a series)"
        schema:
          type: string
          enum:
          - "true"
          - "false"
          - "1"
          - "0"
      - name: format
        in: query
        required: false
        description: "svg, apng, webp, gif, sheet, atlas, json"
        schema:
          type: string
          enum:
          - svg
          - apng
          - webp
          - gif
          - sheet
          - atlas
          - json
          default: svg
      - name: source
        in: query
        required: false
        description: "auto, openface, py-feat, long (which tool wrote the body; auto tells by its columns)"
        schema:
          type: string
          enum:
          - auto
          - openface
          - py-feat
          - long
          default: auto
      - name: min_confidence
        in: query
        required: false
        description: "a number 0..1: rows tracked with less confidence count as untracked"
        schema:
          type: number
          minimum: 0
          maximum: 1
          default: 0.5
      - name: untracked
        in: query
        required: false
        description: skip or hold (what untracked rows show)
        schema:
          type: string
          enum:
          - skip
          - hold
          default: skip
      - name: smoothing
        in: query
        required: false
        description: "a number of seconds 0..2 (Gaussian; 0: none)"
        schema:
          type: number
          minimum: 0.0
          maximum: 2.0
          default: 0
      - name: source_fps
        in: query
        required: false
        description: "the analysed video's frames per second, 1..1000 (py-feat numbers frames)"
        schema:
          type: number
          minimum: 1.0
          maximum: 1000.0
      - name: face_id
        in: query
        required: false
        description: the face to follow in an OpenFace file of several faces
        schema:
          type: integer
          minimum: 0
          maximum: 1000000
      requestBody:
        required: true
        content:
          text/csv:
            schema:
              type: string
          application/json:
            schema:
              type: array
              maxItems: 100000
              items:
                type: object
                additionalProperties: false
                required:
                - time
                - au
                - intensity
                properties:
                  time:
                    type: number
                  au:
                    type:
                    - integer
                    - string
                  intensity:
                    type: number
                    minimum: 0
                    maximum: 1
      responses:
        "200":
          description: The animation
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
            Facestim-Ignored-Units:
              description: Units in the series the model does not draw (binary formats)
              schema:
                type: string
          content:
            image/svg+xml:
              schema:
                type: string
            image/apng:
              schema:
                type: string
                format: binary
            image/webp:
              schema:
                type: string
                format: binary
            image/gif:
              schema:
                type: string
                format: binary
            image/png:
              schema:
                type: string
                format: binary
            application/json:
              schema:
                anyOf:
                - $ref: "#/components/schemas/Animation"
                - $ref: "#/components/schemas/SpriteAtlas"
        "400":
          $ref: "#/components/responses/Problem400"
        "412":
          $ref: "#/components/responses/Problem412"
        "413":
          $ref: "#/components/responses/Problem413"
        "414":
          $ref: "#/components/responses/Problem414"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
  /v1/emotions:
    get:
      operationId: emotions
      summary: "Emotions, synonyms, EMFACS variants and prototypes per rule set"
      tags:
      - model
      parameters: []
      responses:
        "200":
          description: "Emotions, synonyms, EMFACS variants and prototypes per rule set"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Emotions"
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "304":
          description: Not modified
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/action-units:
    get:
      operationId: action_units
      summary: Action units with their FACS descriptions and rules
      tags:
      - model
      parameters: []
      responses:
        "200":
          description: Action units with their FACS descriptions and rules
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ActionUnits"
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "304":
          description: Not modified
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/rulesets:
    get:
      operationId: rulesets
      summary: The rule sets
      tags:
      - model
      parameters: []
      responses:
        "200":
          description: The rule sets
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Rulesets"
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "304":
          description: Not modified
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/populations:
    get:
      operationId: populations
      summary: "Populations, their profiles and norms with sources"
      tags:
      - model
      parameters: []
      responses:
        "200":
          description: "Populations, their profiles and norms with sources"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Populations"
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "304":
          description: Not modified
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/grammar:
    get:
      operationId: grammar
      summary: The face grammar as an AND-OR graph
      tags:
      - model
      parameters: []
      responses:
        "200":
          description: The face grammar as an AND-OR graph
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Grammar"
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "304":
          description: Not modified
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /v1/stimuli/{name}:
    get:
      operationId: stimulus
      summary: A face by its opaque token
      tags:
      - faces
      description: "The face of the readable /v1/faces URL the token was sealed from, under a URL, an ETag and a length that reveal nothing of the face's parameters (for recognition tests): padded to one length per format and drawing style, pixels and markup unchanged (docs/stimuli.md). Tokens come from the exports of POST /v1/forms, the game and the studies; a token opens only in the format it was sealed for, and a tampered, foreign or swapped token is a 404."
      parameters:
      - name: name
        in: path
        required: true
        description: "<token>.png or <token>.svg"
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]+[.](png|svg)$"
      responses:
        "200":
          description: The face
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            image/png:
              schema:
                type: string
                format: binary
            image/svg+xml:
              schema:
                type: string
        "304":
          description: Not modified (If-None-Match matched the ETag)
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
        "400":
          $ref: "#/components/responses/Problem400"
        "404":
          $ref: "#/components/responses/Problem404"
  /v1/forms:
    post:
      operationId: forms
      summary: "A set of randomized forms, exported"
      tags:
      - forms
      description: "The body is a FormSpec (every field optional: {} is the source study's design). Item image URLs are /v1/faces URLs answered with the item's key as ETag. psychopy and gorilla are one file per version (give version); zip streams everything with the images."
      parameters:
      - name: format
        in: query
        required: false
        description: "json, jspsych, psychopy, gorilla, zip, answer-key"
        schema:
          maxLength: 12
          type: string
          enum:
          - json
          - jspsych
          - psychopy
          - gorilla
          - zip
          - answer-key
          default: json
      - name: version
        in: query
        required: false
        description: a version number 1..versions of the spec
        schema:
          type: integer
          minimum: 1
          maximum: 1000
      - name: images
        in: query
        required: false
        description: "png, svg, or png,svg (image formats in the ZIP; default: the spec's image_format)"
        schema:
          maxLength: 8
          type: string
          enum:
          - png
          - svg
          - "png,svg"
          - "svg,png"
      - name: stimuli
        in: query
        required: false
        description: "opaque (images named by tokens that reveal nothing, no answer columns; the default) or readable (/v1/faces URLs with their parameters, answers in the sheets)"
        schema:
          maxLength: 8
          type: string
          enum:
          - opaque
          - readable
          default: opaque
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/FormSpec"
      responses:
        "200":
          description: The export
          content:
            application/json:
              schema:
                type: object
            text/csv:
              schema:
                type: string
            application/zip:
              schema:
                type: string
                format: binary
        "400":
          $ref: "#/components/responses/Problem400"
        "413":
          $ref: "#/components/responses/Problem413"
        "414":
          $ref: "#/components/responses/Problem414"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
  /v1/analysis:
    post:
      operationId: analysis
      summary: The source study's analysis of answers to a form set
      tags:
      - forms
      description: "Confusion matrix, recognition by emotion and intensity, by sex and by age group, and the consistency of repeated items. Rows that cannot be used are counted in rejected_by_reason and the first 100 listed in rejected_rows, not treated as errors."
      parameters:
      - name: format
        in: query
        required: false
        description: "json, csv, svg"
        schema:
          maxLength: 8
          type: string
          enum:
          - json
          - csv
          - svg
          default: json
      - name: chart
        in: query
        required: false
        description: "recognition, sex, age, confusion"
        schema:
          maxLength: 16
          type: string
          enum:
          - recognition
          - sex
          - age
          - confusion
          default: recognition
      - name: table
        in: query
        required: false
        description: "counts, confusion, recognition, recognition_by_group, consistency, rejected_rows"
        schema:
          maxLength: 24
          type: string
          enum:
          - counts
          - confusion
          - recognition
          - recognition_by_group
          - consistency
          - rejected_rows
          default: recognition
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/AnalysisRequest"
      responses:
        "200":
          description: The analysis
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Analysis"
            text/csv:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
        "400":
          $ref: "#/components/responses/Problem400"
        "413":
          $ref: "#/components/responses/Problem413"
        "414":
          $ref: "#/components/responses/Problem414"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
  /v1/studies:
    post:
      operationId: create_study
      summary: Create a study
      tags:
      - studies
      parameters: []
      responses:
        "201":
          description: "The study, its links and its admin token"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/CreatedStudy"
        "400":
          $ref: "#/components/responses/Problem400"
        "413":
          $ref: "#/components/responses/Problem413"
        "414":
          $ref: "#/components/responses/Problem414"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
        "429":
          $ref: "#/components/responses/Problem429"
      description: "The body is the study's settings with its FormSpec (`spec`, every field optional). A spec without a randomization_seed gets a random one, kept with the study and shown in its summary, so that no public route draws the study's faces. The admin token is in the answer once and stored only hashed: keep admin_url. At most 30 studies a minute are created, service-wide."
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/StudySettings"
  /v1/studies/{study_id}:
    get:
      operationId: study
      summary: What a participant's page needs to know of a study
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The study
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/PublicStudy"
        "400":
          $ref: "#/components/responses/Problem400"
        "404":
          $ref: "#/components/responses/Problem404"
    patch:
      operationId: set_study_open
      summary: Open or close a study to new participants
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The study's summary
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/StudySummary"
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
      security:
      - adminToken: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/OpenState"
    delete:
      operationId: delete_study
      summary: Delete a study with every session and answer
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "204":
          description: Deleted
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
      security:
      - adminToken: []
  /v1/studies/{study_id}/summary:
    get:
      operationId: study_summary
      summary: "Responses so far, per version"
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The summary
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/StudySummary"
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
      security:
      - adminToken: []
  /v1/studies/{study_id}/answers.csv:
    get:
      operationId: study_answers
      summary: "Every answer, as the CSV POST /v1/analysis reads"
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: "One row per answer: respondent, age, sex, version, position, item_id, answer, status, response_ms, answered_at, set_key, facestim_version, model_key, q_<question> (analyse it with the spec from the study's summary: rows of another set_key are refused)"
          content:
            text/csv:
              schema:
                type: string
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
      security:
      - adminToken: []
  /v1/studies/{study_id}/analysis:
    get:
      operationId: study_analysis
      summary: The source study's analysis of the answers so far
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      - name: format
        in: query
        required: false
        description: "json: the whole analysis; csv: one table; svg: one chart"
        schema:
          type: string
          enum:
          - json
          - csv
          - svg
          default: json
      - name: table
        in: query
        required: false
        description: "with format=csv"
        schema:
          type: string
          enum:
          - counts
          - confusion
          - recognition
          - recognition_by_group
          - consistency
          - rejected_rows
          default: recognition
      - name: chart
        in: query
        required: false
        description: "with format=svg"
        schema:
          type: string
          enum:
          - recognition
          - confusion
          - sex
          - age
          default: recognition
      - name: include_repeats
        in: query
        required: false
        description: count the second showing of repeated faces in the tables
        schema:
          type: string
          enum:
          - "true"
          - "false"
          default: "true"
      responses:
        "200":
          description: "The analysis, a table or a chart"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Analysis"
            text/csv:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
      security:
      - adminToken: []
  /v1/studies/{study_id}/sessions:
    post:
      operationId: start_session
      summary: Start a participant's session (after consent)
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "201":
          description: The participant's token and first step
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/StartedSession"
        "400":
          $ref: "#/components/responses/Problem400"
        "404":
          $ref: "#/components/responses/Problem404"
        "409":
          $ref: "#/components/responses/Problem409"
        "413":
          $ref: "#/components/responses/Problem413"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
        "429":
          $ref: "#/components/responses/Problem429"
      description: Assigns the next version (round-robin or balanced random). Limited per study to sessions_per_minute and max_participants.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/Consent"
  /v1/studies/{study_id}/session:
    get:
      operationId: session_state
      summary: The participant's next step (resumes a session)
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The participant's next step
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ParticipantState"
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
        "409":
          $ref: "#/components/responses/Problem409"
      security:
      - participantToken: []
  /v1/studies/{study_id}/session/demographics:
    post:
      operationId: give_demographics
      summary: "Answer the demographic questions (once; the same answers again are accepted)"
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The participant's next step
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ParticipantState"
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
        "409":
          $ref: "#/components/responses/Problem409"
        "413":
          $ref: "#/components/responses/Problem413"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
      security:
      - participantToken: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/DemographicAnswers"
  /v1/studies/{study_id}/session/answers:
    post:
      operationId: answer_item
      summary: Answer the face being shown
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The participant's next step
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ParticipantState"
        "400":
          $ref: "#/components/responses/Problem400"
        "401":
          $ref: "#/components/responses/Problem401"
        "404":
          $ref: "#/components/responses/Problem404"
        "409":
          $ref: "#/components/responses/Problem409"
        "413":
          $ref: "#/components/responses/Problem413"
        "415":
          $ref: "#/components/responses/Problem415"
        "422":
          $ref: "#/components/responses/Problem422"
      description: "Committed before the reply. Only the position being shown can be answered; the same answer to an answered position again is accepted (a retry), another is a 409."
      security:
      - participantToken: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/ItemAnswer"
  /studies/new:
    get:
      operationId: create_study_page
      summary: The page that creates a study
      tags:
      - studies
      parameters: []
      responses:
        "200":
          description: The page
          content:
            text/html:
              schema:
                type: string
      description: "Served by the service; no CDN."
  /studies/{study_id}:
    get:
      operationId: participant_page
      summary: The participant's page
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The page
          content:
            text/html:
              schema:
                type: string
        "404":
          description: "No such study: the page, which says so"
          content:
            text/html:
              schema:
                type: string
      description: "Consent, demographics, one face at a time, thanks. Faces are shown through opaque stimulus URLs only."
  /studies/{study_id}/admin:
    get:
      operationId: admin_page
      summary: The researcher's page (admin token in the URL fragment)
      tags:
      - studies
      parameters:
      - name: study_id
        in: path
        required: true
        description: the study's id (22 characters)
        schema:
          type: string
          pattern: "^[A-Za-z0-9_-]{22}$"
      responses:
        "200":
          description: The page
          content:
            text/html:
              schema:
                type: string
        "404":
          description: "No such study: the page, which says so"
          content:
            text/html:
              schema:
                type: string
      description: "Responses so far, Tables 4.1 and 4.2 with the charts, downloads."
  /studies/assets/{name}:
    get:
      operationId: study_asset
      summary: A script or style sheet of the study pages
      tags:
      - studies
      parameters:
      - name: name
        in: path
        required: true
        description: the file
        schema:
          type: string
          enum:
          - study.css
          - common.js
          - participant.js
          - admin.js
          - create.js
      responses:
        "200":
          description: The file
          content:
            text/css:
              schema:
                type: string
            text/javascript:
              schema:
                type: string
        "404":
          $ref: "#/components/responses/Problem404"
  /v1/game/rounds:
    post:
      operationId: game_rounds
      summary: The rounds of a guess-the-emotion game
      tags:
      - game
      description: "1-50 rounds, each an opaque PNG stimulus URL and an opaque answer token: nothing in the answer names the emotion, intensity or identity. Every field of the body is optional (an empty body is {}); the same seed and settings give the same rounds."
      requestBody:
        required: false
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/GameRoundsRequest"
      responses:
        "200":
          description: The rounds
          headers:
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/GameRounds"
        "400":
          $ref: "#/components/responses/Problem400"
        "413":
          $ref: "#/components/responses/Problem413"
        "414":
          $ref: "#/components/responses/Problem414"
        "422":
          $ref: "#/components/responses/Problem422"
  /v1/game/answers:
    post:
      operationId: game_answers
      summary: Check a game answer
      tags:
      - game
      description: "Whether the choice was right, and what the face showed. Only tokens from POST /v1/game/rounds open here: a study's stimulus tokens are refused (422)."
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/GameAnswerRequest"
      responses:
        "200":
          description: The verdict
          headers:
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/GameAnswer"
        "400":
          $ref: "#/components/responses/Problem400"
        "413":
          $ref: "#/components/responses/Problem413"
        "414":
          $ref: "#/components/responses/Problem414"
        "422":
          $ref: "#/components/responses/Problem422"
  /healthz:
    get:
      operationId: healthz
      summary: "Liveness: the process answers"
      tags:
      - meta
      parameters: []
      responses:
        "200":
          description: "Liveness: the process answers"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Health"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
  /readyz:
    get:
      operationId: readyz
      summary: "Readiness: every data file loaded and a face drawn (503 problem if not)"
      tags:
      - meta
      parameters: []
      responses:
        "200":
          description: "Readiness: every data file loaded and a face drawn (503 problem if not)"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Ready"
        "400":
          $ref: "#/components/responses/Problem400"
        "414":
          $ref: "#/components/responses/Problem414"
        "503":
          description: The model cannot draw
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Problem"
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus metrics
      tags:
      - meta
      description: "Requests by route template and status, latency histograms, the body cache, renders by format and exports in flight, in Prometheus' text format 0.0.4. With several workers, the sum over all of them, whichever answers."
      responses:
        "200":
          description: The metrics
          headers:
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            text/plain:
              schema:
                type: string
        "400":
          $ref: "#/components/responses/Problem400"
  /version:
    get:
      operationId: version
      summary: "The package, model and library versions"
      tags:
      - meta
      responses:
        "200":
          description: The versions
          headers:
            Cache-Control:
              $ref: "#/components/headers/CacheControl"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Version"
        "400":
          $ref: "#/components/responses/Problem400"
  /openapi.json:
    get:
      operationId: openapi_json
      summary: This document (JSON)
      tags:
      - meta
      responses:
        "200":
          description: OpenAPI document
          content:
            application/json:
              schema:
                type: object
  /openapi.yaml:
    get:
      operationId: openapi_yaml
      summary: This document (YAML)
      tags:
      - meta
      responses:
        "200":
          description: OpenAPI document
          content:
            application/yaml:
              schema:
                type: object
components:
  parameters:
    emotion:
      name: emotion
      in: query
      required: false
      description: "neutral, happiness, sadness, anger, disgust, fear, surprise (or a synonym such as happy, angry, afraid)"
      schema:
        type: string
        minLength: 1
        maxLength: 32
        default: neutral
        examples:
        - happiness
        - angry
    format:
      name: format
      in: query
      required: false
      description: "svg, png or json"
      schema:
        type: string
        enum:
        - svg
        - png
        - json
        default: svg
    aus:
      name: aus
      in: query
      required: false
      description: "action units with intensities 0-100 or FACS letters A-E, e.g. 1:60,4:80,15:E"
      schema:
        type: string
        minLength: 1
        maxLength: 256
        examples:
        - "1:60,4:80,15:E"
    blend:
      name: blend
      in: query
      required: false
      description: "emotion:weight pairs with weights 0-100, e.g. anger:70,disgust:30"
      schema:
        type: string
        minLength: 1
        maxLength: 256
        examples:
        - "anger:70,disgust:30"
    variant:
      name: variant
      in: query
      required: false
      description: "an EMFACS variant id of the emotion (see /v1/emotions), or random"
      schema:
        type: string
        minLength: 1
        maxLength: 32
        examples:
        - random
        - table-2.2
    intensity:
      name: intensity
      in: query
      required: false
      description: a number 0..100 (percent)
      schema:
        type: number
        minimum: 0
        maximum: 100
        default: 100
    seed:
      name: seed
      in: query
      required: false
      description: "an integer 0..9223372036854775807, or any other text (hashed into a seed)"
      schema:
        type: string
        minLength: 1
        maxLength: 128
        default: "0"
        examples:
        - "42"
        - participant-7
    ruleset:
      name: ruleset
      in: query
      required: false
      description: "paper, refined"
      schema:
        type: string
        enum:
        - paper
        - refined
        default: refined
    population:
      name: population
      in: query
      required: false
      description: "a population id (naw-18-25-female, naw-18-25-male, african-american-18-30-female, african-american-18-30-male, kenyan-18-30-female, kenyan-18-30-male, hk-chinese-18-35-female, hk-chinese-18-35-male, saudi-20-24-female, saudi-20-24-male, iranian-adult-female, iranian-adult-male, naw-18-25, african-american-18-30, kenyan-18-30, hk-chinese-18-35, saudi-20-24, iranian-adult; by year of age: 3dfn-<age>-female (3..40), 3dfn-<age>-male (3..40), 3dfn-<age> (3..40)), an age curve with age= (3dfn-female with age 3..40; 3dfn-male with age 3..40; 3dfn with age 3..40), or a mixture of them as id:weight,id:weight (e.g. naw-18-25-female:50,hk-chinese-18-35-female:50); see /v1/populations"
      schema:
        type: string
        minLength: 1
        maxLength: 512
        default: naw-18-25
        examples:
        - naw-18-25-female
        - "3dfn-female"
        - "naw-18-25-female:50,hk-chinese-18-35-female:50"
    age:
      name: age
      in: query
      required: false
      description: "a year of age along an age curve (3dfn-female with age 3..40; 3dfn-male with age 3..40; 3dfn with age 3..40); folded into the population's id"
      schema:
        type: integer
        minimum: 0
        maximum: 130
    asymmetry:
      name: asymmetry
      in: query
      required: false
      description: "a number 0..1 (0: a symmetric face; 1: each side of each part moves by about one SD on its own)"
      schema:
        type: number
        minimum: 0
        maximum: 1
        default: 0
    size:
      name: size
      in: query
      required: false
      description: an integer 32..2048 (pixels)
      schema:
        type: integer
        minimum: 32
        maximum: 2048
        default: 512
    stroke:
      name: stroke
      in: query
      required: false
      description: "#rgb, #rrggbb (URL-encode '#' as %23) or one of black, white, gray, grey, darkgray, darkgrey, dimgray, dimgrey, silver, red, green, blue, navy, maroon"
      schema:
        type: string
        minLength: 1
        maxLength: 32
        default: "#000000"
        examples:
        - "#333333"
        - navy
    background:
      name: background
      in: query
      required: false
      description: "#rgb, #rrggbb (URL-encode '#' as %23) or one of black, white, gray, grey, darkgray, darkgrey, dimgray, dimgrey, silver, red, green, blue, navy, maroon, or transparent"
      schema:
        type: string
        minLength: 1
        maxLength: 32
        default: "#ffffff"
        examples:
        - "#ffffff"
        - transparent
    line_width:
      name: line_width
      in: query
      required: false
      description: a number 0.25..4
      schema:
        type: number
        minimum: 0.25
        maximum: 4.0
        default: 1
    padding:
      name: padding
      in: query
      required: false
      description: a number 0..0.5
      schema:
        type: number
        minimum: 0.0
        maximum: 0.5
        default: 0.04
    crop:
      name: crop
      in: query
      required: false
      description: head or face
      schema:
        type: string
        enum:
        - head
        - face
        default: head
    from:
      name: from
      in: query
      required: true
      description: "neutral, happiness, sadness, anger, disgust, fear, surprise (or a synonym such as happy, angry, afraid)"
      schema:
        type: string
        minLength: 1
        maxLength: 32
        examples:
        - anger
    to:
      name: to
      in: query
      required: true
      description: "neutral, happiness, sadness, anger, disgust, fear, surprise (or a synonym such as happy, angry, afraid)"
      schema:
        type: string
        minLength: 1
        maxLength: 32
        examples:
        - happiness
    steps:
      name: steps
      in: query
      required: false
      description: an integer 2..101
      schema:
        type: integer
        minimum: 2
        maximum: 101
        default: 9
    transition_format:
      name: format
      in: query
      required: false
      description: "svg, png or json (of the frames' images)"
      schema:
        type: string
        enum:
        - svg
        - png
        - json
        default: svg
        description: format of the frames' image URLs
  headers:
    ETag:
      description: "Strong ETag: the body's key"
      schema:
        type: string
    CacheControl:
      description: Cache lifetime
      schema:
        type: string
  responses:
    Problem400:
      description: "The request's parameters are invalid; the problem names each one"
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem415:
      description: The body must be application/json
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem404:
      description: "No such resource (for a stimulus: the token is not valid)"
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem405:
      description: Method not allowed
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem413:
      description: The body is larger than the limit
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem412:
      description: If-None-Match matched the ETag of the answer (a POST is not answered 304)
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem414:
      description: The query string is longer than the limit
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem422:
      description: The body is well-formed but not a valid request (or an animation over the limits)
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem401:
      description: "A valid token is needed (Authorization: Bearer <token>)"
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem409:
      description: "Not possible at this step (closed or full study, an item not being shown, an answer changed, or the service draws the study's faces with another model: model-changed)"
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Problem429:
      description: "Too many new sessions for this study (or new studies); see Retry-After"
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
  schemas:
    Problem:
      type: object
      required:
      - type
      - title
      - status
      - detail
      - instance
      - parameter
      - value
      - allowed
      - errors
      properties:
        type:
          type: string
          description: URI naming the kind of problem (RFC 9457)
        title:
          type: string
        status:
          type: integer
        detail:
          type: string
        instance:
          type: string
        parameter:
          type:
          - string
          - "null"
          description: the first parameter at fault
        value:
          type:
          - string
          - "null"
        allowed:
          type:
          - string
          - "null"
        errors:
          type: array
          items:
            type: object
            required:
            - parameter
            - detail
            - value
            - allowed
            - code
            properties:
              parameter:
                type:
                - string
                - "null"
              detail:
                type: string
              value:
                type:
                - string
                - "null"
              allowed:
                type:
                - string
                - "null"
              code:
                type: string
    FaceManifest:
      type: object
      required:
      - format
      - key
      - params
      - images
      - versions
      - ruleset
      - face_type
      - variants
      - action_units
      - applied_units
      - identity
      - measurements_mm
      - landmarks
      - curves
      - pupils
      - parse_graph
      - view_box
      - image
      properties:
        format:
          const: facestim.face/1
        key:
          type: string
        params:
          type: object
        images:
          type: object
          required:
          - svg
          - png
          properties:
            svg:
              type: object
              required:
              - url
              - key
              properties:
                url:
                  type: string
                key:
                  type: string
            png:
              type: object
              required:
              - url
              - key
              properties:
                url:
                  type: string
                key:
                  type: string
        versions:
          type: object
          required:
          - model
          - libraries
          properties:
            model:
              type: object
            libraries:
              type: object
        ruleset:
          type: object
          required:
          - id
          - version
          - label
          properties:
            id:
              type: string
            version:
              type: string
            label:
              type: string
        face_type:
          type: string
        variants:
          type: object
        action_units:
          type: array
          items:
            type: object
            required:
            - au
            - name
            - intensity_percent
            properties:
              au:
                type: integer
              name:
                type: string
              intensity_percent:
                type: number
        applied_units:
          type: array
          items:
            type: string
        identity:
          type: object
          required:
          - seed
          - population
          - profile
          - sex
          properties:
            seed:
              type: integer
            population:
              type: object
              required:
              - id
              - label
              properties:
                id:
                  type: string
                label:
                  type: string
            profile:
              type: string
            sex:
              type: string
        measurements_mm:
          type: object
        landmarks:
          type: object
          required:
          - neutral
          - expressed
          properties:
            neutral:
              type: object
              additionalProperties:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
            expressed:
              type: object
              additionalProperties:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
        curves:
          type: array
          items:
            type: object
            required:
            - name
            - kind
            - closed
            - width_mm
            - stroke_width_mm
            - bezier
            properties:
              name:
                type: string
              kind:
                type: string
              closed:
                type: boolean
              width_mm:
                type: number
              stroke_width_mm:
                type: number
              bezier:
                type: array
                items:
                  type: array
                  items:
                    type: array
                    items:
                      type: number
                    minItems: 2
                    maxItems: 2
        pupils:
          type: array
          items:
            type: object
            required:
            - name
            - center
            - radius_mm
            properties:
              name:
                type: string
              center:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
              radius_mm:
                type: number
        parse_graph:
          type: object
        view_box:
          type: object
          required:
          - x
          - "y"
          - width
          - height
          properties:
            x:
              type: number
            "y":
              type: number
            width:
              type: number
            height:
              type: number
        image:
          type: object
          required:
          - size_px
          - stroke
          - background
          properties:
            size_px:
              type: integer
            stroke:
              type: string
            background:
              type: string
    Transition:
      type: object
      required:
      - format
      - key
      - params
      - versions
      - frames
      properties:
        format:
          const: facestim.transition/1
        key:
          type: string
        params:
          type: object
        versions:
          type: object
        frames:
          type: array
          items:
            type: object
            required:
            - index
            - time
            - emotion
            - intensity
            - phase
            - params
            - url
            - key
            properties:
              index:
                type: integer
              time:
                type: number
              emotion:
                type: string
              intensity:
                type: number
              phase:
                enum:
                - from
                - to
              params:
                type: object
              url:
                type: string
              key:
                type: string
    Animation:
      type: object
      required:
      - format
      - key
      - params
      - versions
      - duration
      - fps
      - loop
      - raster_frames
      - frames
      properties:
        format:
          const: facestim.animation/1
        key:
          type: string
        params:
          type: object
        versions:
          type: object
        duration:
          type: number
        fps:
          type: integer
        loop:
          type: boolean
        raster_frames:
          type: integer
        frames:
          type: array
          items:
            type: object
            required:
            - index
            - time
            - phase
            - shown_ms
            - emotion
            - intensity
            - action_units
            - params
            - url
            - key
            properties:
              index:
                type: integer
              time:
                type: number
              phase:
                enum:
                - onset
                - apex
                - offset
                - from
                - neutral
                - to
                - series
              shown_ms:
                type: integer
              emotion:
                type:
                - string
                - "null"
              intensity:
                type: number
              action_units:
                type: object
              params:
                type: object
              url:
                type: string
              key:
                type: string
        series:
          type: object
    SpriteAtlas:
      type: object
      required:
      - frames
      - animations
      - meta
      properties:
        frames:
          type: object
          additionalProperties:
            type: object
            required:
            - frame
            - duration
            properties:
              frame:
                type: object
                required:
                - x
                - "y"
                - w
                - h
                properties:
                  x:
                    type: integer
                  "y":
                    type: integer
                  w:
                    type: integer
                  h:
                    type: integer
              duration:
                type: integer
        animations:
          type: object
          additionalProperties:
            type: array
            items:
              type: string
        meta:
          type: object
          required:
          - image
          - size
          properties:
            image:
              type: string
            size:
              type: object
              required:
              - w
              - h
              properties:
                w:
                  type: integer
                h:
                  type: integer
    Emotions:
      type: object
      required:
      - emotions
      properties:
        emotions:
          type: array
          items:
            type: object
            required:
            - id
            - label
            - synonyms
            - variants
            - prototype
            properties:
              id:
                type: string
              label:
                type: string
              synonyms:
                type: array
                items:
                  type: string
              variants:
                type: array
                items:
                  type: object
                  required:
                  - id
                  - aus
                  - vector_percent
                  - source
                  properties:
                    id:
                      type: string
                    aus:
                      type: string
                    vector_percent:
                      type: object
                    source:
                      type: string
              prototype:
                type: object
    ActionUnits:
      type: object
      required:
      - action_units
      properties:
        action_units:
          type: array
          items:
            type: object
            required:
            - number
            - name
            - description
            - source
            - rules
            properties:
              number:
                type: integer
              name:
                type: string
              description:
                type: string
              source:
                type: string
              rules:
                type: object
    Rulesets:
      type: object
      required:
      - default
      - rulesets
      properties:
        default:
          type: string
        rulesets:
          type: array
          items:
            type: object
            required:
            - id
            - version
            - label
            - default
            - prototypes
            properties:
              id:
                type: string
              version:
                type: string
              label:
                type: string
              default:
                type: boolean
              prototypes:
                type: object
    Populations:
      type: object
      required:
      - default
      - populations
      - curves
      - profiles
      properties:
        default:
          type: string
        populations:
          type: array
          items:
            type: object
            required:
            - id
            - label
            - source
            - caution
            - profiles
            properties:
              id:
                type: string
              label:
                type: string
              source:
                type: string
              caution:
                type: string
              profiles:
                type: array
                items:
                  type: object
                  required:
                  - id
                  - sex
                  - provenance
                  properties:
                    id:
                      type: string
                    sex:
                      type: string
                    provenance:
                      type: object
        curves:
          type: array
          items:
            type: object
            required:
            - id
            - label
            - ages
            - member
            properties:
              id:
                type: string
              label:
                type: string
              ages:
                type: object
              member:
                type: string
        profiles:
          type: array
          items:
            type: object
            required:
            - id
            - label
            - sex
            - age
            - provenance
            - sources
            - norms
            properties:
              id:
                type: string
              label:
                type: string
              sex:
                type: string
              age:
                type: string
              provenance:
                type: object
              sources:
                type: array
                items:
                  type: string
              norms:
                type: array
                items:
                  type: object
    Grammar:
      type: object
      required:
      - name
      - root
      - nodes
      - relations
      properties:
        name:
          type: string
        root:
          type: string
        nodes:
          type: object
        relations:
          type: array
          items:
            type: object
    Health:
      type: object
      required:
      - status
      properties:
        status:
          const: ok
    Ready:
      type: object
      required:
      - status
      properties:
        status:
          const: ready
    Analysis:
      type: object
      required:
      - set_key
      - counts
      - confusion
      - recognition
      - by_sex
      - by_age
      - consistency
      - rejected_by_reason
      - rejected_rows
      properties:
        set_key:
          type: string
        counts:
          type: object
        confusion:
          type: object
        recognition:
          type: array
          items:
            type: object
        by_sex:
          type: array
          items:
            type: object
        by_age:
          type: array
          items:
            type: object
        consistency:
          type: object
        rejected_by_reason:
          type: object
        rejected_rows:
          type: array
          items:
            type: object
        drawn_by:
          type:
          - object
          - "null"
          description: "studies only: the model the study's faces are drawn with (GET /version's package, model_key, model and libraries)"
    AnswerKey:
      description: "An answer key as POST /v1/forms?format=answer-key (or the ZIP's researcher/answer_key.json)\nexported it: only its spec is needed, and its set key proves the spec was not edited."
      properties:
        format:
          const: facestim.answer-key/1
          title: Format
          type: string
        set_key:
          title: Set Key
          type: string
        spec:
          $ref: "#/components/schemas/FormSpec"
      required:
      - format
      - set_key
      - spec
      title: AnswerKey
      type: object
    FormSpec:
      additionalProperties: false
      description: "What to put in a set of forms, how to order it and how to draw its faces."
      properties:
        emotions:
          items:
            type: string
          title: Emotions
          type: array
        intensities:
          items:
            type: integer
          title: Intensities
          type: array
        neutral_items:
          default: 1
          title: Neutral Items
          type: integer
        repeat_intensity:
          anyOf:
          - type: integer
          - type: "null"
          default: 75
          title: Repeat Intensity
        versions:
          default: 10
          title: Versions
          type: integer
        identity:
          default: set
          enum:
          - set
          - version
          - item
          - stratified
          title: Identity
          type: string
        populations:
          items:
            type: string
          title: Populations
          type: array
        practice_items:
          default: 0
          title: Practice Items
          type: integer
        practice_emotions:
          items:
            type: string
          title: Practice Emotions
          type: array
        randomization_seed:
          default: 0
          title: Randomization Seed
          type: integer
        no_same_emotion_adjacent:
          default: true
          title: No Same Emotion Adjacent
          type: boolean
        repeat_min_distance:
          default: 2
          title: Repeat Min Distance
          type: integer
        size:
          default: 512
          title: Size
          type: integer
        image_format:
          default: png
          enum:
          - png
          - svg
          title: Image Format
          type: string
        ruleset:
          anyOf:
          - type: string
          - type: "null"
          default: null
          title: Ruleset
        base_url:
          default: /v1/faces
          title: Base Url
          type: string
      title: FormSpec
      type: object
    AnalysisRequest:
      additionalProperties: false
      description: "The body of POST /v1/analysis: the answers, and the spec or answer key of their forms."
      properties:
        spec:
          anyOf:
          - $ref: "#/components/schemas/FormSpec"
          - type: "null"
          default: null
        answer_key:
          anyOf:
          - $ref: "#/components/schemas/AnswerKey"
          - type: "null"
          default: null
        answers:
          anyOf:
          - type: string
          - items:
              additionalProperties:
                anyOf:
                - type: string
                - type: integer
                - type: number
                - type: "null"
              type: object
            type: array
          title: Answers
        age_bins:
          items:
            type: integer
          title: Age Bins
          type: array
        include_repeats:
          default: true
          title: Include Repeats
          type: boolean
      required:
      - answers
      title: AnalysisRequest
      type: object
    IntensityRange:
      additionalProperties: false
      description: "The difficulty: faces are drawn at whole-percent intensities in [min, max]."
      properties:
        min:
          default: 25
          description: "lowest intensity (percent, 1-100)"
          maximum: 100
          minimum: 0
          title: Min
          type: integer
        max:
          default: 100
          description: "highest intensity (percent, 1-100)"
          maximum: 100
          minimum: 0
          title: Max
          type: integer
      title: IntensityRange
      type: object
    GameRoundsRequest:
      additionalProperties: false
      description: "The body of POST /v1/game/rounds; every field is optional."
      properties:
        rounds:
          default: 10
          description: number of rounds
          maximum: 50
          minimum: 1
          title: Rounds
          type: integer
        intensity:
          $ref: "#/components/schemas/IntensityRange"
        seed:
          anyOf:
          - type: integer
          - type: string
          - type: "null"
          default: null
          description: "replays a game: the same seed and settings give the same rounds on this service (an integer 0..2^63-1 or 1-64 printable ASCII characters); left out, a new game"
          title: Seed
        ruleset:
          anyOf:
          - pattern: "^[A-Za-z0-9][A-Za-z0-9_.:-]{0,63}$"
            type: string
          - type: "null"
          default: null
          description: rule set (see /v1/rulesets)
          title: Ruleset
        population:
          anyOf:
          - maxLength: 512
            minLength: 1
            pattern: "^[A-Za-z0-9][A-Za-z0-9_.:,-]*$"
            type: string
          - type: "null"
          default: null
          description: "population, as /v1/faces takes it: a profile, an age curve or a mixture such as naw-18-25-female:50,hk-chinese-18-35:50 (see /v1/populations)"
          title: Population
        age:
          anyOf:
          - maximum: 130
            minimum: 0
            type: integer
          - type: "null"
          default: null
          description: "a year of age, for a population that is an age curve"
          title: Age
        size:
          default: 512
          description: image size (pixels)
          maximum: 1024
          minimum: 128
          title: Size
          type: integer
      title: RoundsRequest
      type: object
    GameAnswerRequest:
      additionalProperties: false
      description: The body of POST /v1/game/answers.
      properties:
        answer_token:
          description: the round's answer_token
          maxLength: 4096
          minLength: 1
          pattern: "^[A-Za-z0-9_-]+$"
          title: Answer Token
          type: string
        choice:
          description: the emotion chosen (or a synonym)
          maxLength: 32
          minLength: 1
          title: Choice
          type: string
      required:
      - answer_token
      - choice
      title: AnswerRequest
      type: object
    GameRounds:
      type: object
      required:
      - seed
      - choices
      - rounds
      properties:
        seed:
          type: string
          description: give it back to replay this game
        choices:
          type: array
          items:
            type: string
            enum:
            - happiness
            - sadness
            - surprise
            - anger
            - disgust
            - fear
            - neutral
        rounds:
          type: array
          items:
            type: object
            required:
            - round
            - stimulus
            - answer_token
            properties:
              round:
                type: integer
              stimulus:
                type: string
              answer_token:
                type: string
    GameAnswer:
      type: object
      required:
      - correct
      - choice
      - emotion
      - intensity
      properties:
        correct:
          type: boolean
        choice:
          type: string
          enum:
          - happiness
          - sadness
          - surprise
          - anger
          - disgust
          - fear
          - neutral
        emotion:
          type: string
          enum:
          - happiness
          - sadness
          - surprise
          - anger
          - disgust
          - fear
          - neutral
        intensity:
          type:
          - number
          - "null"
          description: "percent; null for neutral"
    Version:
      type: object
      required:
      - package
      - model_key
      - model
      - libraries
      - serving
      properties:
        package:
          type: string
        model_key:
          type: string
          pattern: "^[0-9a-f]{64}$"
          description: "hash of the model and library versions; part of every face key"
        model:
          type: object
          required:
          - package
          - rulesets
          - default_ruleset
          - data_sha256
          properties:
            package:
              type: string
            rulesets:
              type: object
              additionalProperties:
                type: string
            default_ruleset:
              type: string
            data_sha256:
              type: string
        libraries:
          type: object
          additionalProperties:
            type: string
          description: the libraries whose output shapes the bytes
        serving:
          type: object
          additionalProperties:
            type: string
          description: the libraries that serve the requests
    Demographics:
      additionalProperties: false
      description: Which demographic questions the study asks.
      properties:
        age:
          default: true
          title: Age
          type: boolean
        sex:
          default: true
          title: Sex
          type: boolean
        required:
          default: false
          title: Required
          type: boolean
        questions:
          items:
            $ref: "#/components/schemas/Question"
          maxItems: 10
          title: Questions
          type: array
      title: Demographics
      type: object
    Question:
      additionalProperties: false
      description: "A demographic question besides age and sex: a choice, a number or a short text."
      properties:
        id:
          title: Id
          type: string
        label:
          title: Label
          type: string
        kind:
          default: choice
          enum:
          - choice
          - number
          - text
          title: Kind
          type: string
        options:
          items:
            type: string
          title: Options
          type: array
        min:
          anyOf:
          - type: integer
          - type: "null"
          default: null
          title: Min
        max:
          anyOf:
          - type: integer
          - type: "null"
          default: null
          title: Max
        required:
          default: false
          title: Required
          type: boolean
      required:
      - id
      - label
      title: Question
      type: object
    StudySettings:
      additionalProperties: false
      description: The body of POST /v1/studies.
      properties:
        title:
          title: Title
          type: string
        consent:
          default: Taking part is voluntary and anonymous. You may stop at any time.
          title: Consent
          type: string
        spec:
          $ref: "#/components/schemas/FormSpec"
        demographics:
          $ref: "#/components/schemas/Demographics"
        assignment:
          default: balanced-random
          enum:
          - round-robin
          - balanced-random
          title: Assignment
          type: string
        dont_know:
          default: false
          title: Dont Know
          type: boolean
        item_seconds:
          anyOf:
          - maximum: 600
            minimum: 1
            type: integer
          - type: "null"
          default: null
          title: Item Seconds
        session_minutes:
          anyOf:
          - maximum: 1440
            minimum: 1
            type: integer
          - type: "null"
          default: null
          title: Session Minutes
        max_participants:
          default: 1000
          maximum: 5000
          minimum: 1
          title: Max Participants
          type: integer
        sessions_per_minute:
          default: 60
          maximum: 600
          minimum: 1
          title: Sessions Per Minute
          type: integer
        completion_code:
          anyOf:
          - type: string
          - type: "null"
          default: null
          title: Completion Code
        age_bins:
          items:
            type: integer
          title: Age Bins
          type: array
        open:
          default: true
          title: Open
          type: boolean
      required:
      - title
      title: StudySettings
      type: object
    Consent:
      additionalProperties: false
      description: "The body that starts a session: the participant agreed to the consent text."
      properties:
        consent:
          const: true
          title: Consent
          type: boolean
      required:
      - consent
      title: Consent
      type: object
    DemographicAnswers:
      additionalProperties: false
      description: What a participant gives on the demographics page (checked against the study's questions).
      properties:
        age:
          anyOf:
          - maximum: 130
            minimum: 0
            type: integer
          - type: "null"
          default: null
          title: Age
        sex:
          anyOf:
          - enum:
            - female
            - male
            - other
            - unspecified
            type: string
          - type: "null"
          default: null
          title: Sex
        answers:
          additionalProperties:
            anyOf:
            - type: string
            - type: integer
            - type: "null"
          maxProperties: 10
          propertyNames:
            maxLength: 32
          title: Answers
          type: object
      title: DemographicAnswers
      type: object
    ItemAnswer:
      additionalProperties: false
      description: "The body of one answer: which position it answers, the answer, and how long it took."
      properties:
        position:
          maximum: 10000
          minimum: 1
          title: Position
          type: integer
        answer:
          enum:
          - happiness
          - sadness
          - surprise
          - anger
          - disgust
          - fear
          - neutral
          - dont_know
          - timeout
          title: Answer
          type: string
        response_ms:
          maximum: 86400000
          minimum: 0
          title: Response Ms
          type: integer
      required:
      - position
      - answer
      - response_ms
      title: ItemAnswer
      type: object
    OpenState:
      additionalProperties: false
      description: "The body of PATCH /v1/studies/{id}: open or close the study to new participants."
      properties:
        open:
          title: Open
          type: boolean
      required:
      - open
      title: OpenState
      type: object
    ParticipantState:
      type: object
      required:
      - stage
      - progress
      - item
      - next_stimulus
      - expires_at
      - completion_code
      properties:
        stage:
          enum:
          - demographics
          - items
          - done
          - expired
        progress:
          type: object
          required:
          - answered
          - total
          properties:
            answered:
              type: integer
            total:
              type: integer
        item:
          type:
          - object
          - "null"
          required:
          - position
          - stimulus
          - practice
          - time_limit_ms
          properties:
            position:
              type: integer
            stimulus:
              type: string
              description: an opaque stimulus URL
            practice:
              type: boolean
            time_limit_ms:
              type:
              - integer
              - "null"
        next_stimulus:
          type:
          - string
          - "null"
        expires_at:
          type:
          - integer
          - "null"
        completion_code:
          type:
          - string
          - "null"
    PublicStudy:
      type: object
      required:
      - id
      - title
      - consent
      - open
      - demographics
      - choices
      - dont_know
      - items
      - item_seconds
      - session_minutes
      properties:
        id:
          type: string
        title:
          type: string
        consent:
          type: string
        open:
          type: boolean
        demographics:
          type: object
        choices:
          type: array
          items:
            type: string
        dont_know:
          type: boolean
        items:
          type: integer
        item_seconds:
          type:
          - integer
          - "null"
        session_minutes:
          type:
          - integer
          - "null"
    StartedSession:
      type: object
      required:
      - token
      - state
      properties:
        token:
          type: string
          description: the participant's bearer token
        state:
          $ref: "#/components/schemas/ParticipantState"
    CreatedStudy:
      type: object
      required:
      - id
      - admin_token
      - participant_url
      - admin_url
      - study
      properties:
        id:
          type: string
        admin_token:
          type: string
        participant_url:
          type: string
        admin_url:
          type: string
        study:
          $ref: "#/components/schemas/PublicStudy"
    StudySummary:
      type: object
      required:
      - id
      - open
      - created_at
      - set_key
      - model
      - participant_url
      - settings
      - sessions
      - by_version
      properties:
        id:
          type: string
        open:
          type: boolean
        created_at:
          type: integer
        set_key:
          type: string
        model:
          type: object
          required:
          - study
          - service
          - same
          properties:
            study:
              type:
              - object
              - "null"
              description: "what drew the study's faces when it was created (GET /version's package, model_key, model and libraries); null for a study created before studies kept it"
            service:
              type: object
              description: the same of this service now
            same:
              type:
              - boolean
              - "null"
              description: "whether the model keys agree; when false, participants are refused (409 model-changed)"
        participant_url:
          type: string
        settings:
          type: object
        sessions:
          type: object
          required:
          - started
          - completed
          - in_progress
          - answers
          properties:
            started:
              type: integer
            completed:
              type: integer
            in_progress:
              type: integer
            answers:
              type: integer
        by_version:
          type: array
          items:
            type: object
            required:
            - version
            - started
            - completed
            properties:
              version:
                type: integer
              started:
                type: integer
              completed:
                type: integer
  securitySchemes:
    adminToken:
      type: http
      scheme: bearer
      description: a study's admin token
    participantToken:
      type: http
      scheme: bearer
      description: a participant's session token
