openapi: 3.1.0
info:
  title: morphspace
  version: 0.1.0
  description: |
    Spaces of shapes from morphing (Alexa, chapter 5). Register n base objects
    and a two-object morph; synthesise any object of the space from its
    weights (eq. 5.31) and find the weights of a given object with
    asynchronous analysis jobs (5.5). Errors are RFC 9457 problem+json with a
    stable `code`. The same service serves a web explorer at `/` (HTML, not
    part of this API). The rendered reference is served at `/docs`.
  license:
    name: MIT OR Apache-2.0
    identifier: MIT OR Apache-2.0
servers:
  - url: /
    description: The service that serves this document.
tags:
  - { name: health, description: 'Liveness, readiness, metrics and this document.' }
  - { name: spaces, description: 'Spaces: n base objects of one kind and a morph, with their precomputation.' }
  - { name: synthesis, description: 'Objects of a space from weights or coordinates (5.31), animations, glTF, and one morph m(A, B, t).' }
  - { name: analysis, description: 'The weights of a given object (5.32 to 5.35), as a job or at once.' }
  - { name: jobs, description: 'Analysis jobs: state, progress events, cancel, paging.' }
  - { name: webhooks, description: "Signed notifications of jobs' ends." }
  - { name: deliveries, description: 'What the service POSTs to a registered webhook endpoint (served by you, not by the service).' }
security:
  - {}
  - bearer: []
paths:
  /healthz:
    get:
      operationId: healthz
      tags: [health]
      summary: Liveness; the process serves.
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
  /readyz:
    get:
      operationId: readyz
      tags: [health]
      summary: Readiness; the database answers.
      responses:
        '200':
          description: Ready.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
        '503': { $ref: '#/components/responses/Problem' }
  /metrics:
    get:
      operationId: metrics
      tags: [health]
      summary: Prometheus metrics (requests, queue depth, job durations, morph evaluations).
      responses:
        '200':
          description: Metrics in the Prometheus text format.
          content:
            text/plain:
              schema: { type: string }
        '503': { $ref: '#/components/responses/Problem' }
  /openapi.yaml:
    get:
      operationId: openapi
      tags: [health]
      summary: This document, byte for byte.
      responses:
        '200':
          description: The OpenAPI document.
          content:
            application/yaml:
              schema: { type: string }
  /v1/spaces:
    post:
      operationId: createSpace
      tags: [spaces]
      summary: Register a space from its bases.
      parameters:
        - $ref: '#/components/parameters/idempotencyKey'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/CreateSpace' }
            example: { name: example, kind: vector, bases: [{ values: [0, 0, 0] }, { values: [1, 0, 0] }, { values: [0, 1, 1] }] }
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '201':
          description: Created; the precomputation (Gram matrix, M, quality) is done. A retry with the same Idempotency-Key replays this response (header Idempotent-Replayed).
          headers:
            Location:
              schema: { type: string }
              description: /v1/spaces/{id}
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Space' }
              example:
                id: 1bc5dc81-3bae-45ce-bcb6-ada2cd583413
                name: example
                kind: vector
                morph: linear
                distance: l2
                base_count: 3
                dimension: 2
                object_size: 3
                linear: true
                quality: { singular_values: [1.0, 1.0], condition_ratio: 1.0, rank: 2, independent: true }
                align: none
                alignment: null
                created_at: '2026-12-18T07:38:48.405Z'
          links:
            GetSpace: { operationId: getSpace, parameters: { id: '$response.body#/id' } }
            GetBase: { operationId: getBase, parameters: { id: '$response.body#/id', index: '0' } }
            Synthesize: { operationId: synthesize, parameters: { id: '$response.body#/id' } }
            SynthesizePng: { operationId: synthesizePng, parameters: { id: '$response.body#/id' } }
            SynthesizeObj: { operationId: synthesizeObj, parameters: { id: '$response.body#/id' } }
            SynthesizeSvg: { operationId: synthesizeSvg, parameters: { id: '$response.body#/id' } }
            Animate: { operationId: animate, parameters: { id: '$response.body#/id' } }
            AnimatePng: { operationId: animatePng, parameters: { id: '$response.body#/id' } }
            AnimateSvg: { operationId: animateSvg, parameters: { id: '$response.body#/id' } }
            AnimateGlb: { operationId: animateGlb, parameters: { id: '$response.body#/id' } }
            SubmitAnalysis: { operationId: submitAnalysis, parameters: { id: '$response.body#/id' } }
            DeleteSpace: { operationId: deleteSpace, parameters: { id: '$response.body#/id' } }
            GetProperties: { operationId: getProperties, parameters: { id: '$response.body#/id' } }
            GetModes: { operationId: getModes, parameters: { id: '$response.body#/id' } }
        '400': { $ref: '#/components/responses/Problem' }
        '403':
          description: The tenant keeps as many spaces as --max-spaces allows (space_quota_exceeded).
          content:
            application/problem+json:
              schema: { $ref: '#/components/schemas/Problem' }
        '409': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
    get:
      operationId: listSpaces
      tags: [spaces]
      summary: Spaces, oldest first, paged.
      parameters:
        - $ref: '#/components/parameters/limit'
        - $ref: '#/components/parameters/from'
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: A page of spaces.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SpaceList' }
        '422': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: getSpace
      tags: [spaces]
      summary: One space, with its quality and alignment.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The space.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Space' }
        '404': { $ref: '#/components/responses/Problem' }
    delete:
      operationId: deleteSpace
      tags: [spaces]
      summary: Delete a space; its unfinished jobs are canceled.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '204': { description: Deleted. }
        '404': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/bases/{index}:
    parameters:
      - $ref: '#/components/parameters/id'
      - name: index
        in: path
        required: true
        schema: { type: integer, minimum: 0 }
    get:
      operationId: getBase
      tags: [spaces]
      summary: One base object of a space, aligned as the space holds it.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: Base `index` as an object of the space's kind.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Object' }
        '404': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/properties:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: getProperties
      tags: [spaces]
      summary: The morph's properties on this space (seed 5.1, 5.12 to 5.14), checked on sampled triples.
      description: >-
        The identities m(A, B, 0) = A and m(A, B, 1) = B, linearity (5.12), distributivity (5.13) and
        compositionability (5.6, 5.7), each as the largest residual over 24 seeded triples of bases and syntheses
        at random weights, with parameters drawn from [-0.5, 1.5], divided by the largest distance between two bases.
        A property holds where its residual is at most its `tolerance`; the space is neat (5.14) where linearity and
        distributivity hold. `at` says where the residual was largest: the triple and the parameters, enough to
        recompute it with /v1/morph. Computed once per space however many ask, in at most half of the compute pool, and kept; a request
        waits --derived-wait seconds for it, then answers 202 (ask again at Location after Retry-After, which
        joins the same computation). A computation nobody asks for in --derived-linger seconds is canceled.
      responses:
        '202': { $ref: '#/components/responses/Computing' }
        '200':
          description: The checks.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SpaceProperties' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/modes:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: getModes
      tags: [spaces]
      summary: The principal modes of the space's bases (seed 5.6), as menpo's and scalismo's shape models give them.
      description: >-
        The PCA of the bases' values about their mean: the thin SVD of the centred bases, variances s_k^2 / (n - 1)
        largest first (numpy's and scikit-learn's convention), each mode's fraction of the total and the cumulative
        fraction, and each mode's unit direction as an object of the space's kind (the sign makes its entry of
        largest magnitude positive). Modes below rounding are left out, so at most n - 1 remain. Exact for a linear
        space (`exact`), whose points are the mean plus a combination of the directions; for a non-linear morph the
        space is curved and the modes are those of its bases as points, a linear approximation near their mean.
        Computed once per space and kept, as the properties are (202 while it runs past --derived-wait).
      responses:
        '202': { $ref: '#/components/responses/Computing' }
        '200':
          description: The modes.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SpaceModes' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/synthesize:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: synthesize
      tags: [synthesis]
      summary: The object of the space at given weights or coordinates.
      description: >-
        JSON is the canonical answer. An image space also answers PNG, a mesh space OBJ and a polygon space SVG, chosen
        by `Accept` (image/png, model/obj, image/svg+xml; weights and specificity as RFC 9110 says, JSON where they
        tie) or by the query `?format=json|png|obj|svg`, which wins over `Accept`. An `Accept` that admits neither JSON nor the space's
        rendition is a 406 not_acceptable. Each rendition also has its own operation (synthesizePng, synthesizeObj,
        synthesizeSvg), whose one answer suits generated clients.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SynthesizeRequest' }
            example: { weights: [0.2, 0.5, 0.3] }
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The synthesised object, or the objects of a batch of points.
          content:
            application/json:
              schema:
                oneOf:
                  - $ref: '#/components/schemas/Synthesis'
                  - $ref: '#/components/schemas/SynthesisBatch'
              example: { object: { values: [0.5, 0.3, 0.3] }, weights: [0.2, 0.5, 0.3], coordinates: [0.5, 0.3], morph_calls: 0 }
            image/png:
              schema: { $ref: '#/components/schemas/PngBytes' }
            model/obj:
              schema: { $ref: '#/components/schemas/ObjText' }
            image/svg+xml:
              schema: { $ref: '#/components/schemas/SvgText' }
        '400': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/synthesize/png:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: synthesizePng
      tags: [synthesis]
      summary: The object at given weights or coordinates as PNG (image spaces; others answer 422 naming format).
      description: One point only (a batch of `points` is a 422); an `Accept` that does not admit image/png is a 406.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SynthesizeRequest' }
      responses:
        '200':
          description: The synthesised object.
          content:
            image/png:
              schema: { $ref: '#/components/schemas/PngBytes' }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/synthesize/obj:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: synthesizeObj
      tags: [synthesis]
      summary: The object at given weights or coordinates as Wavefront OBJ (mesh spaces; others answer 422 naming format).
      description: One point only (a batch of `points` is a 422); an `Accept` that does not admit model/obj is a 406.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SynthesizeRequest' }
      responses:
        '200':
          description: The synthesised object.
          content:
            model/obj:
              schema: { $ref: '#/components/schemas/ObjText' }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/synthesize/svg:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: synthesizeSvg
      tags: [synthesis]
      summary: The object at given weights or coordinates as SVG (polygon spaces; others answer 422 naming format).
      description: One point only (a batch of `points` is a 422); an `Accept` that does not admit image/svg+xml is a 406.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SynthesizeRequest' }
      responses:
        '200':
          description: The synthesised object.
          content:
            image/svg+xml:
              schema: { $ref: '#/components/schemas/SvgText' }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/animate:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: animate
      tags: [synthesis]
      summary: Frames along a curve through keyframes (seed 5.6).
      description: |
        The curve runs through the keyframes in coordinate space, linearly or
        by Catmull-Rom (cubic Hermite with chord tangents, for uneven key
        times), and is sampled at `frames` evenly spaced times over the span
        of the key times, ends included (or `fps` frames per second of that
        span; default 30 per second). A frame at a key time is exactly the
        synthesis at that key. At most 1000 frames and 2^23 values in all.
        JSON is the canonical answer. An image space also answers an animated PNG (image/apng), a polygon space an SMIL
        animation (image/svg+xml) and a mesh space glTF 2.0 (model/gltf-binary: a weights channel over morph targets, or
        baked frames for non-linear spaces), chosen by `Accept` or by `?format=json|png|svg|glb` (which wins), as for
        synthesize; each also has its own operation (animatePng, animateSvg, animateGlb).
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnimateRequest' }
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The frames.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Animation' }
            image/apng:
              schema: { $ref: '#/components/schemas/PngBytes' }
            image/svg+xml:
              schema: { $ref: '#/components/schemas/SvgText' }
            model/gltf-binary:
              schema: { $ref: '#/components/schemas/GlbBytes' }
        '400': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/animate/png:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: animatePng
      tags: [synthesis]
      summary: Frames along a curve through keyframes as an animated PNG (image spaces; others answer 422 naming format).
      description: The body and sampling of animate; an `Accept` that does not admit image/apng is a 406.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnimateRequest' }
      responses:
        '200':
          description: The animation.
          content:
            image/apng:
              schema: { $ref: '#/components/schemas/PngBytes' }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/animate/svg:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: animateSvg
      tags: [synthesis]
      summary: Frames along a curve through keyframes as an SMIL animation (polygon spaces; others answer 422 naming format).
      description: The body and sampling of animate; an `Accept` that does not admit image/svg+xml is a 406.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnimateRequest' }
      responses:
        '200':
          description: The animation.
          content:
            image/svg+xml:
              schema: { $ref: '#/components/schemas/SvgText' }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/animate/glb:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: animateGlb
      tags: [synthesis]
      summary: Frames along a curve through keyframes as glTF 2.0 (mesh spaces; others answer 422 naming format).
      description: The body and sampling of animate; an `Accept` that does not admit model/gltf-binary is a 406.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnimateRequest' }
      responses:
        '200':
          description: The animation.
          content:
            model/gltf-binary:
              schema: { $ref: '#/components/schemas/GlbBytes' }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '406': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/gltf:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: exportGltf
      tags: [synthesis]
      summary: A linear mesh space as glTF 2.0 (.glb) morph targets.
      description: The mesh is B0 with the n-1 morph targets B_i - B0, so glTF's weights are the space's coordinates. Spaces of other kinds or non-linear morphs answer 422.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The .glb file.
          content:
            model/gltf-binary:
              schema: { $ref: '#/components/schemas/GlbBytes' }
        '404': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
  /v1/morph:
    post:
      operationId: morph
      tags: [synthesis]
      summary: One two-object morph m(A, B, t), t any real number.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/MorphRequest' }
            example: { kind: vector, a: { values: [0, 0] }, b: { values: [1, 2] }, t: 1.5 }
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The in-between (or extrapolated) object.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/MorphResult' }
              example: { object: { values: [1.5, 3.0] } }
        '400': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
  /v1/spaces/{id}/analyses:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: submitAnalysis
      tags: [analysis]
      summary: Enqueue an analysis job for an object of the space's kind.
      parameters:
        - $ref: '#/components/parameters/idempotencyKey'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnalysisRequest' }
            example: { method: cyclic, object: { values: [0.5, 0.3, 0.3] }, options: { max_cycles: 3 } }
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '503': { $ref: '#/components/responses/Problem' }
        '202':
          description: Enqueued (on disk).
          headers:
            Location:
              schema: { type: string }
              description: /v1/jobs/{id}
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
              example:
                id: 5c0e8f61-2b1e-4f5e-9a51-8d7a3c9b0e42
                type: analysis
                space_id: 1bc5dc81-3bae-45ce-bcb6-ada2cd583413
                status: enqueued
                method: cyclic
                progress: null
                result: null
                results: null
                error: null
                attempts: 0
                enqueued_at: '2026-12-18T07:38:49.112Z'
                started_at: null
                finished_at: null
          links:
            GetJob: { operationId: getJob, parameters: { id: '$response.body#/id' } }
            JobEvents: { operationId: jobEvents, parameters: { id: '$response.body#/id' } }
            CancelJob: { operationId: cancelJob, parameters: { id: '$response.body#/id' } }
        '400': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '409': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429':
          description: The tenant's queue is full (queue_full) or its rate limit is reached (rate_limited); retry after the Retry-After seconds.
          headers:
            Retry-After:
              schema: { type: integer }
          content:
            application/problem+json:
              schema: { $ref: '#/components/schemas/Problem' }
  /v1/spaces/{id}/analyze:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: analyzeNow
      tags: [analysis]
      summary: Analyse an object at once, without a job, for the methods whose cost is bounded before they start.
      description: >-
        The body of submitAnalysis, answered 200 with the result that a job would hold. It serves `least_squares`
        and `projection` on linear spaces, and `auto` where it resolves to one of them; an iterative method
        (`cyclic`, `annealing`, `gauss_newton`, or `auto` on a non-linear space) is a 422 `use_jobs` naming `method`: submit it to
        /v1/spaces/{id}/analyses. No row is written; every request limit applies.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnalysisRequest' }
            example: { object: { values: [0.5, 0.3, 0.3] } }
      responses:
        '200':
          description: The analysis, or a batch's entries in input order.
          content:
            application/json:
              schema:
                oneOf:
                  - $ref: '#/components/schemas/AnalysisResult'
                  - $ref: '#/components/schemas/AnalysisBatch'
              example:
                weights: [0.2, 0.5, 0.3]
                coordinates: [0.5, 0.3]
                distance: 0.0
                method_distance: 0.0
                evaluations: { morph: 0, distance: 1 }
                phases: [{ name: least_squares, evaluations: { morph: 0, distance: 1 }, distance: 0.0, steps: 1 }]
                stopped: converged
                budget_exhausted: false
                method: least_squares
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/jobs:
    get:
      operationId: listJobs
      tags: [jobs]
      summary: Jobs, oldest first, filtered and paged.
      description: A page holds at most `limit` jobs, and fewer where the results of its batch jobs pass 8 MiB (a page always holds one job); `next` then says where the next page begins.
      parameters:
        - name: status
          in: query
          required: false
          schema: { $ref: '#/components/schemas/JobStatus' }
        - name: space_id
          in: query
          required: false
          schema: { type: string }
        - $ref: '#/components/parameters/limit'
        - $ref: '#/components/parameters/from'
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: A page of jobs.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/JobList' }
        '422': { $ref: '#/components/responses/Problem' }
  /v1/jobs/{id}:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: getJob
      tags: [jobs]
      summary: One job, with its progress, result or error.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The job.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '404': { $ref: '#/components/responses/Problem' }
  /v1/jobs/{id}/events:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: jobEvents
      tags: [jobs]
      summary: Server-sent events of a job's progress, ending with its final state.
      description: |
        Each `progress` event carries the Job (as JSON) when its status or
        progress changed, with `results` null: a batch's entries come once,
        in the `end` event, which carries the finished Job with all of them,
        after which the stream closes. Progress is written at most every 0.5 s.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: An event stream.
          content:
            text/event-stream:
              schema:
                description: >-
                  Server-sent events (the WHATWG event-stream format): `event: progress` or `event: end`, each with a
                  `data:` line holding a Job as JSON, and `retry:`; it ends after `end`. As OpenAPI 3.1 has it, the
                  schema is that of each event (JobEvent); a client that reads the whole body at once gets it as text.
                anyOf:
                  - $ref: '#/components/schemas/JobEvent'
                  - type: string
        '404': { $ref: '#/components/responses/Problem' }
  /v1/jobs/{id}/cancel:
    parameters:
      - $ref: '#/components/parameters/id'
    post:
      operationId: cancelJob
      tags: [jobs]
      summary: Cancel an enqueued or processing job.
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '202':
          description: Canceled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '404': { $ref: '#/components/responses/Problem' }
        '409': { $ref: '#/components/responses/Problem' }
  /v1/webhooks:
    get:
      operationId: listWebhooks
      tags: [webhooks]
      summary: The tenant's webhook endpoints, oldest first (at most 100).
      responses:
        '401': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
        '200':
          description: The endpoints, without their secrets.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/WebhookList' }
    post:
      operationId: createWebhook
      tags: [webhooks]
      summary: Register an endpoint for signed job events; its secret is shown here only.
      description: >-
        Events (WebhookEvent, a thin event: fetch the job for its result) are POSTed per the Standard Webhooks
        specification: headers `webhook-id` (the same on every retry of one delivery: deduplicate by it),
        `webhook-timestamp` (Unix seconds) and `webhook-signature` (`v1,` and the base64 HMAC-SHA256, keyed by the
        base64 after `whsec_`, over `id.timestamp.body`). The event is written in the transaction that ends the
        job (a transactional outbox), so it survives crashes and restarts; it is delivered at least once. A
        non-2xx answer or none within 10 s is retried with exponential backoff from 1 s (doubling, at most 1 h,
        jitter +-50%) for --webhook-retry-seconds (default a day); up to 3 redirects are followed. An endpoint
        whose attempts fail --webhook-disable-after times in a row (default 100) is disabled and says why. By
        default deliveries go only to public addresses: loopback, private, shared, link-local (cloud metadata),
        multicast and reserved ranges are refused in the URL and after DNS resolution, also on redirects;
        --webhook-allow-private lifts that for tests and private deployments.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/WebhookRequest' }
      responses:
        '201':
          description: Registered.
          headers:
            Location:
              schema: { type: string }
              description: /v1/webhooks/{id}
          content:
            application/json:
              schema: { $ref: '#/components/schemas/WebhookCreated' }
          links:
            GetWebhook: { operationId: getWebhook, parameters: { id: '$response.body#/id' } }
            WebhookDeliveries: { operationId: listDeliveries, parameters: { id: '$response.body#/id' } }
            DeleteWebhook: { operationId: deleteWebhook, parameters: { id: '$response.body#/id' } }
        '400': { $ref: '#/components/responses/Problem' }
        '401': { $ref: '#/components/responses/Problem' }
        '403': { $ref: '#/components/responses/Problem' }
        '413': { $ref: '#/components/responses/Problem' }
        '415': { $ref: '#/components/responses/Problem' }
        '422': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/webhooks/{id}:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: getWebhook
      tags: [webhooks]
      summary: One endpoint, without its secret.
      responses:
        '200':
          description: The endpoint.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Webhook' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
    delete:
      operationId: deleteWebhook
      tags: [webhooks]
      summary: Delete an endpoint and its delivery log; its pending deliveries are dropped.
      responses:
        '204': { description: Deleted. }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
  /v1/webhooks/{id}/deliveries:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      operationId: listDeliveries
      tags: [webhooks]
      summary: An endpoint's delivery log, newest first (the last 100).
      responses:
        '200':
          description: The deliveries.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/DeliveryList' }
        '401': { $ref: '#/components/responses/Problem' }
        '404': { $ref: '#/components/responses/Problem' }
        '429': { $ref: '#/components/responses/Limited' }
        '503': { $ref: '#/components/responses/Problem' }
webhooks:
  jobEnded:
    post:
      operationId: jobEnded
      tags: [deliveries]
      # Served by the receiver, not called by a client: generators that
      # honour x-internal (openapi-generator) make no client method of it.
      x-internal: true
      summary: A job ended; POSTed to each endpoint registered for the event, and to a submission's one-off webhook.
      description: >-
        Signed per the Standard Webhooks specification as createWebhook describes; delivered at least once, so
        deduplicate by the webhook-id header. Answer 2xx within 10 s; anything else is retried.
      parameters:
        - { name: webhook-id, in: header, required: true, schema: { type: string } }
        - { name: webhook-timestamp, in: header, required: true, schema: { type: string } }
        - { name: webhook-signature, in: header, required: true, schema: { type: string } }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/WebhookEvent' }
      responses:
        '200': { description: Received; any 2xx will do. }
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: With --api-keys set every /v1 call needs one of the keys; each key is a tenant that sees only its own spaces and jobs.
  parameters:
    idempotencyKey:
      name: Idempotency-Key
      in: header
      required: false
      description: A retry with the same key and body replays the first response; a different body is a 422, a retry while the first is still handled a 409.
      schema: { type: string, minLength: 1, maxLength: 255 }
    id:
      name: id
      in: path
      required: true
      schema: { type: string }
    limit:
      name: limit
      in: query
      required: false
      schema: { type: integer, minimum: 1, maximum: 1000, default: 20 }
    from:
      name: from
      in: query
      required: false
      description: Cursor, the `next` of the previous page (opaque, tenant-local, stable across restarts); absent for the first page.
      schema: { type: string, pattern: '^[A-Za-z0-9_-]{10}[AEIMQUYcgkosw048]$' }
  responses:
    Computing:
      description: The view is being computed; ask again at Location (this same URL) after Retry-After seconds.
      headers:
        Location:
          schema: { type: string }
        Retry-After:
          schema: { type: integer }
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Computing' }
    Limited:
      description: The tenant's rate limit (--rate-limit) is reached (code rate_limited); retry after the Retry-After seconds.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Problem:
      description: "An RFC 9457 problem. A 503 with Retry-After means the database is locked, read-only or full (storage_unavailable), the request took longer than --request-timeout (request_timeout), or the compute pool's queue is full (compute_busy); retry. A 413 is a body beyond --max-body (payload_too_large), an object or space beyond --max-object-values or --max-space-values (too_many_values, checked from a PNG's or PLY's header before decoding), or a request whose working memory exceeds --max-inflight-bytes (too_much_memory). A 422 non_finite_result means the computed object is not finite (or beyond 1e150), naming the input that led there; weights, coordinates and t are bounded to [-1e6, 1e6]."
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
          example:
            type: 'urn:morphspace:problem:invalid_field'
            title: Unprocessable Entity
            status: 422
            detail: 'object.values: expected 3 numbers, got 2'
            code: invalid_field
            field: object.values
  schemas:
    Computing:
      type: object
      required: [status, detail]
      properties:
        status: { type: string, const: computing }
        detail: { type: string }
    Health:
      type: object
      required: [status]
      properties:
        status: { type: string, const: ok }
    DeliveryStatus:
      type: string
      enum: [pending, delivered, failed]
    SubmittedWebhook:
      type: object
      required: [url]
      description: 'In the 202 of a submission with a one-off `webhook` only: its endpoint and signing secret, shown in this answer only (an idempotent replay of it omits `secret`).'
      properties:
        url: { type: string }
        secret: { type: string }
    Frame:
      type: object
      required: [time, weights, coordinates, object]
      description: One frame of an animation.
      properties:
        time: { type: number }
        weights: { type: array, items: { type: number } }
        coordinates: { type: array, items: { type: number } }
        object: { $ref: '#/components/schemas/Object' }
    Problem:
      type: object
      required: [type, title, status, detail, code]
      properties:
        type: { type: string }
        title: { type: string }
        status: { type: integer }
        detail: { type: string }
        code:
          type: string
          description: "Stable machine-readable error code; each has one HTTP status: bad_request 400, malformed_json 400, unauthorized 401, space_quota_exceeded 403, webhook_quota_exceeded 403, not_found 404, route_not_found 404, method_not_allowed 405, not_acceptable 406, canceled 409, space_deleted 409, job_finished 409, request_in_progress 409, payload_too_large 413, too_many_values 413, too_much_memory 413, unsupported_media_type 415, invalid_body 422, invalid_field 422, idempotency_key_reused 422, method_not_applicable 422, morph_failed 422, non_finite_result 422, use_jobs 422, computation_too_long 422, rate_limited 429, queue_full 429, internal 500, storage_unavailable 503, request_timeout 503, compute_busy 503."
          enum: [bad_request, malformed_json, unauthorized, space_quota_exceeded, webhook_quota_exceeded, not_found, route_not_found, method_not_allowed, not_acceptable, canceled, space_deleted, job_finished, request_in_progress, payload_too_large, too_many_values, too_much_memory, unsupported_media_type, invalid_body, invalid_field, idempotency_key_reused, method_not_applicable, morph_failed, non_finite_result, use_jobs, computation_too_long, rate_limited, queue_full, internal, storage_unavailable, request_timeout, compute_busy]
        field: { type: string, description: 'The offending input, such as bases[3].values.' }
    PngBytes:
      type: string
      format: binary
      contentMediaType: image/png
      description: 8 bits a sample; each value clamped to [0, 1], times 255, rounded half to even (as numpy's round).
    GlbBytes:
      type: string
      format: binary
      contentMediaType: model/gltf-binary
      description: A binary glTF 2.0 file (.glb).
    ObjText:
      type: string
      description: Wavefront OBJ text (v and f lines).
    SvgText:
      type: string
      description: An SVG document.
    LinearMorph:
      type: string
      enum: [linear]
      description: "The morph of vector and image spaces: the weighted sum (the seed's linear morph, 5.13)."
    ImageMorph:
      type: string
      enum: [linear, warp, warp_tps]
      description: "linear (the weighted sum of pixels, and of landmarks if any); warp (landmarked images: the landmarks interpolated, both images warped onto them piecewise affinely over the first base's Delaunay triangulation of the landmarks and the image's corners and edge midpoints, then cross-dissolved; past t in [0, 1] the landmarks extrapolate, a caricature, and the dissolve weight is clamped to [0, 1]); warp_tps (the same with a thin-plate-spline warp, evaluated every 8 pixels and bilinear between). The warps need at least 3 landmarks on every base; warp_tps takes at most 512 (its system is dense)."
    Distance:
      type: string
      enum: [l2, l1]
      description: "l2 (Euclidean) or l1, between objects as vectors of their values."
    NoAlign:
      type: string
      enum: [none]
      description: "Vector and image bases are not aligned."
    PolygonMorph:
      type: string
      enum: [linear, arap, intrinsic]
      description: "linear; arap (as-rigid-as-possible, Alexa et al. 2000); intrinsic (edge lengths and angles, Sederberg et al. 1993)."
    Align:
      type: string
      enum: [none, pca]
      description: "none, or pca: each polygon or mesh base moved to its centroid and principal axes (seed 5.6)."
    MeshMorph:
      type: string
      enum: [linear, arap, intrinsic]
      description: "linear; arap (as-rigid-as-possible over the triangles); intrinsic (3-D meshes: arap's rotations with each face's metric on its log-Euclidean geodesic, S(t) = S^t, so that a face's volume factor changes geometrically and twists do not swell)."
    Interpolation:
      type: string
      enum: [linear, catmull_rom]
      description: "linear, or catmull_rom: cubic Hermite with chord tangents."
    AutoMethod:
      type: string
      enum: [auto]
      description: "auto, the default method."
    MorphResult:
      type: object
      required: [object]
      properties:
        object: { $ref: '#/components/schemas/Object' }
    SpaceProperties:
      type: object
      required: [samples, seed, neat, identity, linearity, distributivity, compositionability]
      properties:
        samples: { type: integer, minimum: 1 }
        seed: { type: integer, minimum: 0 }
        neat: { type: boolean, description: 'Linearity and distributivity hold (5.14).' }
        identity: { $ref: '#/components/schemas/PropertyCheck' }
        linearity: { $ref: '#/components/schemas/PropertyCheck' }
        distributivity: { $ref: '#/components/schemas/PropertyCheck' }
        compositionability: { $ref: '#/components/schemas/PropertyCheck' }
    PropertyCheck:
      type: object
      required: [holds, largest_residual, tolerance, at]
      properties:
        holds: { type: boolean, description: 'largest_residual is at most tolerance.' }
        largest_residual: { type: number, description: 'Relative to the largest distance between two bases.' }
        tolerance: { type: number, description: "1e-9; 1e-7 for compositionability, whose residual comes from a line search that places t to 1.5e-8." }
        at: { anyOf: [{ $ref: '#/components/schemas/PropertyEvidence' }, { type: 'null' }] }
    PropertyEvidence:
      type: object
      required: [sample, a, b, c, parameters]
      description: >-
        The sample with the largest residual. identity: d(m(A,B,0), A) and d(m(A,B,1), B). linearity x, y, z:
        m(m(A,B,x), m(A,B,y), z) against m(A, B, x + z(y - x)). distributivity x, z: m(m(A,B,x), m(A,C,x), z) against
        m(A, m(B,C,z), x). compositionability tau, s, side: the distance from the line of (A, B) to m(A,C',s) (side 0)
        or m(C',B,s) (side 1), C' = m(A,B,tau).
      properties:
        sample: { type: integer, minimum: 0 }
        a: { $ref: '#/components/schemas/SampledObject' }
        b: { $ref: '#/components/schemas/SampledObject' }
        c: { $ref: '#/components/schemas/SampledObject' }
        parameters:
          type: object
          additionalProperties: { type: number }
    SampledObject:
      description: A base by index, or the synthesis at weights drawn in the simplex.
      oneOf:
        - $ref: '#/components/schemas/SampledBase'
        - $ref: '#/components/schemas/SampledSynthesis'
    SampledBase:
      type: object
      required: [base]
      additionalProperties: false
      properties:
        base: { type: integer, minimum: 0 }
    SampledSynthesis:
      type: object
      required: [weights]
      additionalProperties: false
      properties:
        weights: { type: array, items: { type: number } }
    SpaceModes:
      type: object
      required: [exact, mean, total_variance, modes]
      properties:
        exact: { type: boolean, description: 'The space is linear, so the modes span it exactly.' }
        mean: { $ref: '#/components/schemas/Object' }
        total_variance: { type: number, minimum: 0 }
        modes: { type: array, items: { $ref: '#/components/schemas/Mode' } }
    Mode:
      type: object
      required: [variance, sd, fraction, cumulative, direction]
      properties:
        variance: { type: number, minimum: 0 }
        sd: { type: number, minimum: 0 }
        fraction: { type: number, minimum: 0, maximum: 1 }
        cumulative: { type: number, minimum: 0, maximum: 1 }
        direction: { $ref: '#/components/schemas/Object' }
    Kind:
      type: string
      enum: [vector, image, polygon, mesh]
    Object:
      description: An object in the JSON form of its kind.
      oneOf:
        - $ref: '#/components/schemas/VectorObject'
        - $ref: '#/components/schemas/ImageObject'
        - $ref: '#/components/schemas/PngImage'
        - $ref: '#/components/schemas/PolygonObject'
        - $ref: '#/components/schemas/MeshObject'
        - $ref: '#/components/schemas/ObjMesh'
        - $ref: '#/components/schemas/PlyMesh'
    VectorObject:
      type: object
      additionalProperties: false
      required: [values]
      properties:
        values: { type: array, items: { type: number }, minItems: 1 }
    ImageObject:
      type: object
      additionalProperties: false
      required: [width, height, channels, pixels]
      properties:
        width: { type: integer, minimum: 1 }
        height: { type: integer, minimum: 1 }
        channels: { type: integer, enum: [1, 3, 4] }
        pixels:
          type: array
          items: { type: number }
          description: width x height x channels values, row-major, channels interleaved, nominally 0..1.
        landmarks: { $ref: '#/components/schemas/Landmarks' }
    Landmarks:
      type: array
      maxItems: 4096
      items: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
      description: "Points [x, y] in pixel units: the image spans [0, width] x [0, height], y down, and pixel (i, j) has its centre at (i + 0.5, j + 0.5). Every image of a space has the same number, in the same order. The warp morphs move them; other morphs interpolate them as values, and distances count them like pixels. A synthesised image carries its landmarks, which may lie outside the image when extrapolated; an object sent in must have them inside."
    PngImage:
      type: object
      additionalProperties: false
      required: [png]
      properties:
        png: { type: string, description: 'Base64 PNG; grey is 1 channel, RGB 3, with alpha 4.' }
        landmarks: { $ref: '#/components/schemas/Landmarks' }
    PolygonObject:
      type: object
      additionalProperties: false
      required: [points]
      properties:
        points:
          type: array
          minItems: 3
          items: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
    MeshObject:
      type: object
      additionalProperties: false
      required: [vertices, faces]
      properties:
        vertices:
          type: array
          minItems: 3
          items: { type: array, items: { type: number }, minItems: 2, maxItems: 3 }
        faces:
          type: array
          minItems: 1
          items: { type: array, items: { type: integer, minimum: 0 }, minItems: 3, maxItems: 3 }
    ObjMesh:
      type: object
      additionalProperties: false
      required: [obj]
      properties:
        obj: { type: string, description: 'Wavefront OBJ text (v and f lines).' }
    PlyMesh:
      type: object
      additionalProperties: false
      required: [ply]
      properties:
        ply: { type: string, description: 'ASCII PLY text, or a binary PLY as base64 (vertex x, y, z; face vertex_indices).' }
    Alignment:
      type: object
      required: [rotation, translation]
      description: 'The rigid transform applied to a base: aligned = rotation p + translation.'
      properties:
        rotation: { type: array, items: { type: array, items: { type: number } } }
        translation: { type: array, items: { type: number } }
    CreateSpace:
      description: The bases are objects of the space's kind, all of one size (and, for meshes and polygons, one connectivity).
      oneOf:
        - $ref: '#/components/schemas/CreateVectorSpace'
        - $ref: '#/components/schemas/CreateImageSpace'
        - $ref: '#/components/schemas/CreatePolygonSpace'
        - $ref: '#/components/schemas/CreateMeshSpace'
    CreateVectorSpace:
      type: object
      additionalProperties: false
      required: [kind, bases]
      properties:
        name: { type: [string, 'null'], maxLength: 200 }
        kind: { type: string, const: vector }
        morph: { anyOf: [{ $ref: '#/components/schemas/LinearMorph' }, { type: 'null' }], default: linear }
        distance: { anyOf: [{ $ref: '#/components/schemas/Distance' }, { type: 'null' }], default: l2 }
        align: { anyOf: [{ $ref: '#/components/schemas/NoAlign' }, { type: 'null' }], default: none }
        bases:
          type: array
          minItems: 2
          maxItems: 1024
          items: { $ref: '#/components/schemas/VectorObject' }
    CreateImageSpace:
      type: object
      additionalProperties: false
      required: [kind, bases]
      properties:
        name: { type: [string, 'null'], maxLength: 200 }
        kind: { type: string, const: image }
        morph: { anyOf: [{ $ref: '#/components/schemas/ImageMorph' }, { type: 'null' }], default: linear }
        distance: { anyOf: [{ $ref: '#/components/schemas/Distance' }, { type: 'null' }], default: l2 }
        align: { anyOf: [{ $ref: '#/components/schemas/NoAlign' }, { type: 'null' }], default: none }
        bases:
          type: array
          minItems: 2
          maxItems: 1024
          items:
            oneOf:
              - $ref: '#/components/schemas/ImageObject'
              - $ref: '#/components/schemas/PngImage'
    CreatePolygonSpace:
      type: object
      additionalProperties: false
      required: [kind, bases]
      properties:
        name: { type: [string, 'null'], maxLength: 200 }
        kind: { type: string, const: polygon }
        morph: { anyOf: [{ $ref: '#/components/schemas/PolygonMorph' }, { type: 'null' }], default: linear }
        distance: { anyOf: [{ $ref: '#/components/schemas/Distance' }, { type: 'null' }], default: l2 }
        align: { anyOf: [{ $ref: '#/components/schemas/Align' }, { type: 'null' }], default: none }
        bases:
          type: array
          minItems: 2
          maxItems: 1024
          items: { $ref: '#/components/schemas/PolygonObject' }
    CreateMeshSpace:
      type: object
      additionalProperties: false
      required: [kind, bases]
      properties:
        name: { type: [string, 'null'], maxLength: 200 }
        kind: { type: string, const: mesh }
        morph: { anyOf: [{ $ref: '#/components/schemas/MeshMorph' }, { type: 'null' }], default: linear }
        distance: { anyOf: [{ $ref: '#/components/schemas/Distance' }, { type: 'null' }], default: l2 }
        align: { anyOf: [{ $ref: '#/components/schemas/Align' }, { type: 'null' }], default: none }
        bases:
          type: array
          minItems: 2
          maxItems: 1024
          items:
            oneOf:
              - $ref: '#/components/schemas/MeshObject'
              - $ref: '#/components/schemas/ObjMesh'
              - $ref: '#/components/schemas/PlyMesh'
    Quality:
      type: object
      required: [singular_values, condition_ratio, rank, independent]
      properties:
        singular_values: { type: array, items: { type: number } }
        condition_ratio: { type: number, minimum: 0, maximum: 1 }
        rank: { type: integer, minimum: 0 }
        independent: { type: boolean }
    Space:
      type: object
      required: [id, name, kind, morph, distance, base_count, dimension, object_size, linear, quality, align, alignment, created_at]
      properties:
        id: { type: string }
        name: { type: [string, 'null'] }
        kind: { $ref: '#/components/schemas/Kind' }
        morph: { type: string }
        distance: { type: string }
        base_count: { type: integer, minimum: 2 }
        dimension: { type: integer, minimum: 1 }
        object_size: { type: integer, minimum: 1 }
        linear: { type: boolean }
        quality: { $ref: '#/components/schemas/Quality' }
        align: { $ref: '#/components/schemas/Align' }
        alignment:
          type: [array, 'null']
          items: { $ref: '#/components/schemas/Alignment' }
        created_at: { type: string, format: date-time }
    SpaceList:
      type: object
      required: [results, total, limit, from, next]
      properties:
        results: { type: array, items: { $ref: '#/components/schemas/Space' } }
        total: { type: integer }
        limit: { type: integer }
        from: { type: [string, 'null'], description: 'The cursor this page was asked from; null for the first page.' }
        next: { type: [string, 'null'], description: 'Cursor of the next page; null on the last.' }
    SynthesizeRequest:
      type: object
      additionalProperties: false
      description: >-
        Exactly one of weights (n, summing to 1), coordinates (n - 1, B0 as zero) or modes (coefficients in standard
        deviations along the principal modes of getModes, as scalismo's and menpo's models take them: the point whose
        weights are the mean's 1/n each plus c_k times each mode's; for a linear space the object is
        mean + sum c_k sd_k direction_k; fewer coefficients than modes leave the rest at 0), or points, a batch of 1 to
        4096 such points answered as SynthesisBatch (JSON only; errors name points[i].weights). In request bodies an
        optional field given as null means the field is absent.
      properties:
        weights: { type: [array, 'null'], items: { type: number, minimum: -1000000, maximum: 1000000 } }
        coordinates: { type: [array, 'null'], items: { type: number, minimum: -1000000, maximum: 1000000 } }
        modes: { type: [array, 'null'], items: { type: number } }
        points:
          type: [array, 'null']
          items: { $ref: '#/components/schemas/SynthesisPoint' }
    SynthesisPoint:
      type: object
      additionalProperties: false
      description: Exactly one of weights, coordinates or modes.
      properties:
        weights: { type: [array, 'null'], items: { type: number, minimum: -1000000, maximum: 1000000 } }
        coordinates: { type: [array, 'null'], items: { type: number, minimum: -1000000, maximum: 1000000 } }
        modes: { type: [array, 'null'], items: { type: number } }
    SynthesisBatch:
      type: object
      required: [objects]
      properties:
        objects: { type: array, items: { $ref: '#/components/schemas/Synthesis' }, description: 'One per point, in order.' }
    Synthesis:
      type: object
      required: [object, weights, coordinates, morph_calls]
      properties:
        object: { $ref: '#/components/schemas/Object' }
        weights: { type: array, items: { type: number } }
        coordinates: { type: array, items: { type: number } }
        morph_calls: { type: integer, minimum: 0, description: 'Black-box morphs used (0 for the linear weighted sum).' }
    MorphRequest:
      description: m(a, b, t) for two objects of one kind and size; t may be any real number.
      oneOf:
        - $ref: '#/components/schemas/MorphVectorRequest'
        - $ref: '#/components/schemas/MorphImageRequest'
        - $ref: '#/components/schemas/MorphPolygonRequest'
        - $ref: '#/components/schemas/MorphMeshRequest'
    MorphVectorRequest:
      type: object
      additionalProperties: false
      required: [kind, a, b, t]
      properties:
        kind: { type: string, const: vector }
        morph: { anyOf: [{ $ref: '#/components/schemas/LinearMorph' }, { type: 'null' }], default: linear }
        a: { $ref: '#/components/schemas/VectorObject' }
        b: { $ref: '#/components/schemas/VectorObject' }
        t: { type: number }
    MorphImageRequest:
      type: object
      additionalProperties: false
      required: [kind, a, b, t]
      properties:
        kind: { type: string, const: image }
        morph: { anyOf: [{ $ref: '#/components/schemas/ImageMorph' }, { type: 'null' }], default: linear }
        a: 
          oneOf:
            - $ref: '#/components/schemas/ImageObject'
            - $ref: '#/components/schemas/PngImage'
        b: 
          oneOf:
            - $ref: '#/components/schemas/ImageObject'
            - $ref: '#/components/schemas/PngImage'
        t: { type: number }
    MorphPolygonRequest:
      type: object
      additionalProperties: false
      required: [kind, a, b, t]
      properties:
        kind: { type: string, const: polygon }
        morph: { anyOf: [{ $ref: '#/components/schemas/PolygonMorph' }, { type: 'null' }], default: linear }
        a: { $ref: '#/components/schemas/PolygonObject' }
        b: { $ref: '#/components/schemas/PolygonObject' }
        t: { type: number }
    MorphMeshRequest:
      type: object
      additionalProperties: false
      required: [kind, a, b, t]
      properties:
        kind: { type: string, const: mesh }
        morph: { anyOf: [{ $ref: '#/components/schemas/MeshMorph' }, { type: 'null' }], default: linear }
        a: 
          oneOf:
            - $ref: '#/components/schemas/MeshObject'
            - $ref: '#/components/schemas/ObjMesh'
            - $ref: '#/components/schemas/PlyMesh'
        b: 
          oneOf:
            - $ref: '#/components/schemas/MeshObject'
            - $ref: '#/components/schemas/ObjMesh'
            - $ref: '#/components/schemas/PlyMesh'
        t: { type: number }
    Keyframe:
      type: object
      additionalProperties: false
      required: [time]
      description: A key time and exactly one of weights (n) or coordinates (n - 1).
      properties:
        time: { type: number }
        weights: { type: [array, 'null'], items: { type: number, minimum: -1000000, maximum: 1000000 } }
        coordinates: { type: [array, 'null'], items: { type: number, minimum: -1000000, maximum: 1000000 } }
    AnimateRequest:
      type: object
      additionalProperties: false
      required: [keyframes]
      properties:
        keyframes: { type: array, minItems: 1, maxItems: 1000, items: { $ref: '#/components/schemas/Keyframe' } }
        frames: { type: [integer, 'null'], minimum: 1, maximum: 1000 }
        fps: { type: [number, 'null'], exclusiveMinimum: 0 }
        interpolation: { anyOf: [{ $ref: '#/components/schemas/Interpolation' }, { type: 'null' }], default: catmull_rom }
    Animation:
      type: object
      required: [frames, morph_calls]
      properties:
        frames: { type: array, items: { $ref: '#/components/schemas/Frame' } }
        morph_calls: { type: integer, minimum: 0 }
    AnalysisRequest:
      description: >-
        Exactly one of `object`, or `objects`: a batch of 1 to --max-batch (default 10000) objects, whose values
        together are bounded by --max-space-values. In a batch, an object that is not an object of the space's kind
        fails the request (422 naming objects[i]); one that is but does not fit the space (another size, other faces)
        fails its own entry (a Problem naming objects[i]), not the batch, and so does one whose analysis fails. In request bodies an optional
        field given as null means the field is absent.
        Each method is its own schema, told apart by `method`: a `const` in each, absent or null in AutoAnalysis only,
        so exactly one matches (no `discriminator` keyword, which would make `method` required where the service
        takes its absence for `auto`). Each has the options that method takes; the defaults given are the service's, so a client may send them. An option the method does not take is a
        422 naming it.
      oneOf:
        - $ref: '#/components/schemas/AutoAnalysis'
        - $ref: '#/components/schemas/LeastSquaresAnalysis'
        - $ref: '#/components/schemas/ProjectionAnalysis'
        - $ref: '#/components/schemas/CyclicAnalysis'
        - $ref: '#/components/schemas/AnnealingAnalysis'
        - $ref: '#/components/schemas/GaussNewtonAnalysis'
    AutoAnalysis:
      type: object
      additionalProperties: false
      description: >-
        least_squares for linear l2 spaces, projection for other linear ones, gauss_newton otherwise; the options are those of the method it resolves to (none on a linear space).
      properties:
        method: { anyOf: [{ $ref: '#/components/schemas/AutoMethod' }, { type: 'null' }], default: auto }
        object: { anyOf: [{ $ref: '#/components/schemas/Object' }, { type: 'null' }] }
        objects: { type: [array, 'null'], minItems: 1, items: { $ref: '#/components/schemas/Object' } }
        options: { anyOf: [{ $ref: '#/components/schemas/AutoOptions' }, { type: 'null' }] }
        webhook: { anyOf: [{ $ref: '#/components/schemas/OneOffWebhook' }, { type: 'null' }] }
    LeastSquaresAnalysis:
      type: object
      additionalProperties: false
      description: >-
        The l2-closest weights on a linear space, from the cached factor of the bases' Gram matrix (exact to rounding).
      required: [method]
      properties:
        method: { type: string, const: least_squares }
        object: { anyOf: [{ $ref: '#/components/schemas/Object' }, { type: 'null' }] }
        objects: { type: [array, 'null'], minItems: 1, items: { $ref: '#/components/schemas/Object' } }
        options: { anyOf: [{ $ref: '#/components/schemas/NoOptions' }, { type: 'null' }] }
        webhook: { anyOf: [{ $ref: '#/components/schemas/OneOffWebhook' }, { type: 'null' }] }
    ProjectionAnalysis:
      type: object
      additionalProperties: false
      description: >-
        The seed's axis projection with the SVD of M (5.32), on linear spaces.
      required: [method]
      properties:
        method: { type: string, const: projection }
        object: { anyOf: [{ $ref: '#/components/schemas/Object' }, { type: 'null' }] }
        objects: { type: [array, 'null'], minItems: 1, items: { $ref: '#/components/schemas/Object' } }
        options: { anyOf: [{ $ref: '#/components/schemas/NoOptions' }, { type: 'null' }] }
        webhook: { anyOf: [{ $ref: '#/components/schemas/OneOffWebhook' }, { type: 'null' }] }
    CyclicAnalysis:
      type: object
      additionalProperties: false
      description: >-
        The seed's cyclic line minimisation (5.33), then, with refine, a local refinement.
      required: [method]
      properties:
        method: { type: string, const: cyclic }
        object: { anyOf: [{ $ref: '#/components/schemas/Object' }, { type: 'null' }] }
        objects: { type: [array, 'null'], minItems: 1, items: { $ref: '#/components/schemas/Object' } }
        options: { anyOf: [{ $ref: '#/components/schemas/CyclicOptions' }, { type: 'null' }] }
        webhook: { anyOf: [{ $ref: '#/components/schemas/OneOffWebhook' }, { type: 'null' }] }
    AnnealingAnalysis:
      type: object
      additionalProperties: false
      description: >-
        The seed's simulated annealing (5.34, 5.35), then, with refine, a local refinement.
      required: [method]
      properties:
        method: { type: string, const: annealing }
        object: { anyOf: [{ $ref: '#/components/schemas/Object' }, { type: 'null' }] }
        objects: { type: [array, 'null'], minItems: 1, items: { $ref: '#/components/schemas/Object' } }
        options: { anyOf: [{ $ref: '#/components/schemas/AnnealingOptions' }, { type: 'null' }] }
        webhook: { anyOf: [{ $ref: '#/components/schemas/OneOffWebhook' }, { type: 'null' }] }
    GaussNewtonAnalysis:
      type: object
      additionalProperties: false
      description: >-
        Not in the seed: Levenberg-Marquardt on the synthesis residual, started from the least-squares weights of the bases as plain vectors or from the closest base; phases linear_start, refine, and, when refine ends above 1e-8 of the target's size, a restart phase per restart (options.restarts).
      required: [method]
      properties:
        method: { type: string, const: gauss_newton }
        object: { anyOf: [{ $ref: '#/components/schemas/Object' }, { type: 'null' }] }
        objects: { type: [array, 'null'], minItems: 1, items: { $ref: '#/components/schemas/Object' } }
        options: { anyOf: [{ $ref: '#/components/schemas/GaussNewtonOptions' }, { type: 'null' }] }
        webhook: { anyOf: [{ $ref: '#/components/schemas/OneOffWebhook' }, { type: 'null' }] }
    NoOptions:
      type: object
      additionalProperties: false
      maxProperties: 0
      description: least_squares and projection take no options.
    CyclicOptions:
      type: object
      additionalProperties: false
      properties:
        tolerance: { type: number, minimum: 0, default: 1.0e-8 }
        max_evaluations: { type: integer, minimum: 1, default: 200000 }
        max_seconds: { type: number, exclusiveMinimum: 0, description: 'Default 600, or --max-job-seconds where that is lower; beyond --max-job-seconds is a 422.' }
        max_cycles: { type: integer, minimum: 1, default: 5 }
        refine: { type: boolean, default: true }
    AnnealingOptions:
      type: object
      additionalProperties: false
      properties:
        tolerance: { type: number, minimum: 0, default: 1.0e-8 }
        max_evaluations: { type: integer, minimum: 1, default: 200000 }
        max_seconds: { type: number, exclusiveMinimum: 0, description: 'Default 600, or --max-job-seconds where that is lower; beyond --max-job-seconds is a 422.' }
        refine: { type: boolean, default: true }
        initial_temperature: { type: number, exclusiveMinimum: 0, description: 'Default a tenth of the first approximation''s distance.' }
        cooling: { type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.995 }
        seed: { type: integer, minimum: 0, default: 0 }
        range: { type: array, items: { type: number }, minItems: 2, maxItems: 2, default: [0, 1], description: 'The box [lo, hi] each weight is drawn from.' }
    GaussNewtonOptions:
      type: object
      additionalProperties: false
      properties:
        tolerance: { type: number, minimum: 0, default: 1.0e-8 }
        max_evaluations: { type: integer, minimum: 1, default: 200000 }
        max_seconds: { type: number, exclusiveMinimum: 0, description: 'Default 600, or --max-job-seconds where that is lower; beyond --max-job-seconds is a 422.' }
        restarts:
          type: integer
          minimum: 0
          maximum: 64
          default: 2
          description: >-
            Restarts at most when refine ends above 1e-8 of the target's size, from the two closest bases, then from the
            end of a cyclic search (a phase cyclic), then from the other bases; 0 for data known to lie off the space.
    AutoOptions:
      type: object
      additionalProperties: false
      description: >-
        Those of gauss_newton, for a non-linear space; a linear space takes none. No defaults are given here, as they
        depend on the space: those of gauss_newton apply.
      properties:
        tolerance: { type: number, minimum: 0 }
        max_evaluations: { type: integer, minimum: 1 }
        max_seconds: { type: number, exclusiveMinimum: 0 }
        restarts: { type: integer, minimum: 0, maximum: 64 }
    JobEvent:
      type: object
      description: One server-sent event of a job's stream; `data` is a Job as JSON.
      required: [data]
      properties:
        event: { type: string, enum: [progress, end] }
        data: { type: string }
        id: { type: string }
        retry: { type: integer }
    JobStatus:
      type: string
      enum: [enqueued, processing, succeeded, failed, canceled]
    Evaluations:
      type: object
      required: [morph, distance]
      properties:
        morph: { type: integer, minimum: 0 }
        distance: { type: integer, minimum: 0 }
    Progress:
      type: object
      required: [phase, evaluations, best_distance, best_weights, step, temperature]
      properties:
        phase: { type: [string, 'null'], description: 'The phase running: the method (linear_start for gauss_newton), refine, or restart (gauss_newton).' }
        evaluations: { $ref: '#/components/schemas/Evaluations' }
        best_distance: { type: [number, 'null'] }
        best_weights: { type: [array, 'null'], items: { type: number } }
        step: { type: integer, minimum: 0, description: 'Cycle, sweep, annealing step or axis.' }
        temperature: { type: [number, 'null'], description: 'Annealing''s kT.' }
        done: { type: integer, minimum: 0, description: 'A batch job''s entries written (phase batch; evaluations count this attempt''s).' }
        total: { type: integer, minimum: 1, description: 'A batch job''s objects.' }
    Phase:
      type: object
      required: [name, evaluations, distance, steps]
      properties:
        name: { type: string }
        evaluations: { $ref: '#/components/schemas/Evaluations' }
        distance: { type: [number, 'null'] }
        steps: { type: integer, minimum: 0 }
    AnalysisResult:
      type: object
      required: [weights, coordinates, distance, method_distance, evaluations, phases, stopped, budget_exhausted, method]
      properties:
        weights: { type: array, items: { type: number, minimum: -1000000, maximum: 1000000 }, description: 'Within [-1e6, 1e6], the range synthesis accepts: where the method''s point lies beyond, the point where the line from the centroid to it meets the bound, with `stopped: weight_bound`.' }
        coordinates: { type: array, items: { type: number, minimum: -1000000, maximum: 1000000 } }
        distance: { type: number, minimum: 0, description: 'Distance from the object to the synthesis at `weights`.' }
        method_distance: { type: number, minimum: 0, description: 'Distance of the method''s own final object (before refinement).' }
        evaluations: { $ref: '#/components/schemas/Evaluations' }
        phases: { type: array, items: { $ref: '#/components/schemas/Phase' } }
        stopped: { type: string, enum: [converged, max_cycles, max_evaluations, max_seconds, weight_bound] }
        budget_exhausted: { type: boolean, description: 'Stopped on max_evaluations or max_seconds, not on convergence.' }
        method: { type: string }
    WebhookRequest:
      type: object
      additionalProperties: false
      required: [url]
      properties:
        url: { type: string, maxLength: 2048, description: 'An absolute http or https URL, without credentials.' }
        events:
          type: [array, 'null']
          minItems: 1
          items: { $ref: '#/components/schemas/WebhookEventType' }
          description: 'Default: all three.'
    WebhookEventType:
      type: string
      enum: [job.succeeded, job.failed, job.canceled]
    Webhook:
      type: object
      required: [id, url, events, enabled, disabled_at, disabled_reason, consecutive_failures, created_at]
      properties:
        id: { type: string }
        url: { type: string }
        events: { type: array, items: { $ref: '#/components/schemas/WebhookEventType' } }
        enabled: { type: boolean, description: 'False once disabled for failing; delete and register it again.' }
        disabled_at: { type: [string, 'null'], format: date-time }
        disabled_reason: { type: [string, 'null'] }
        consecutive_failures: { type: integer, minimum: 0, description: 'Failed attempts in a row over all its deliveries.' }
        created_at: { type: string, format: date-time }
    WebhookCreated:
      type: object
      description: A Webhook, and its signing secret, shown only here.
      required: [id, url, events, enabled, disabled_at, disabled_reason, consecutive_failures, created_at, secret]
      properties:
        id: { type: string }
        url: { type: string }
        events: { type: array, items: { $ref: '#/components/schemas/WebhookEventType' } }
        enabled: { type: boolean }
        disabled_at: { type: [string, 'null'], format: date-time }
        disabled_reason: { type: [string, 'null'] }
        consecutive_failures: { type: integer, minimum: 0 }
        created_at: { type: string, format: date-time }
        secret: { type: string, pattern: '^whsec_', description: 'The signing secret: whsec_ and the base64 of the HMAC key.' }
    WebhookList:
      type: object
      required: [results, total]
      properties:
        results: { type: array, items: { $ref: '#/components/schemas/Webhook' } }
        total: { type: integer, minimum: 0 }
    Delivery:
      type: object
      required: [id, event, job_id, status, attempts, last_status_code, last_error, next_attempt_at, created_at, delivered_at]
      properties:
        id: { type: string, description: 'The webhook-id header, the same on every attempt.' }
        event: { $ref: '#/components/schemas/WebhookEventType' }
        job_id: { type: string }
        status: { $ref: '#/components/schemas/DeliveryStatus' }
        attempts: { type: integer, minimum: 0 }
        last_status_code: { type: [integer, 'null'] }
        last_error: { type: [string, 'null'] }
        next_attempt_at: { type: [string, 'null'], format: date-time }
        created_at: { type: string, format: date-time }
        delivered_at: { type: [string, 'null'], format: date-time }
    DeliveryList:
      type: object
      required: [results, limit]
      properties:
        results: { type: array, items: { $ref: '#/components/schemas/Delivery' } }
        limit: { type: integer }
    WebhookEvent:
      type: object
      description: >-
        The body POSTed to an endpoint (the webhooks section's jobEnded), signed as createWebhook describes.
      required: [type, timestamp, data]
      properties:
        type: { $ref: '#/components/schemas/WebhookEventType' }
        timestamp: { type: string, format: date-time, description: 'When the job ended.' }
        data:
          type: object
          required: [id, space_id, status, method, finished_at]
          properties:
            id: { type: string, description: 'The job; GET /v1/jobs/{id} for its result.' }
            space_id: { type: string }
            status: { $ref: '#/components/schemas/JobStatus' }
            method: { type: string }
            finished_at: { type: string, format: date-time }
    OneOffWebhook:
      type: object
      additionalProperties: false
      required: [url]
      description: 'A submission''s own endpoint, told of the job''s end (any of the three events), signed with `secret` (whsec_ and the base64 of at least 24 random bytes; one of 32 is made and answered in the 202 when absent). Only for jobs.'
      properties:
        url: { type: string, maxLength: 2048 }
        secret: { type: [string, 'null'], pattern: '^whsec_' }
    AnalysisEntry:
      description: One object's entry in a batch, in input order; the result of its own analysis (bit for bit what a job over that object alone gives), or the problem that failed it.
      oneOf:
        - $ref: '#/components/schemas/AnalysisResult'
        - $ref: '#/components/schemas/Problem'
    AnalysisBatch:
      type: object
      required: [results]
      properties:
        results: { type: array, items: { $ref: '#/components/schemas/AnalysisEntry' } }
    Job:
      type: object
      required: [id, type, space_id, status, method, progress, result, results, error, attempts, enqueued_at, started_at, finished_at]
      properties:
        id: { type: string }
        type: { type: string, const: analysis }
        space_id: { type: string }
        status: { $ref: '#/components/schemas/JobStatus' }
        method: { type: string, description: 'The method that runs (auto resolved at submission).' }
        progress: { anyOf: [{ $ref: '#/components/schemas/Progress' }, { type: 'null' }] }
        result: { anyOf: [{ $ref: '#/components/schemas/AnalysisResult' }, { type: 'null' }] }
        results:
          type: [array, 'null']
          description: >-
            A batch job's entries written so far, in input order (null for a job over one object, whose answer is
            `result`). They are written in chunks of about a second of computation each, so a crash loses at most
            the chunk in flight, and a resumed attempt continues after the last chunk written. A canceled or failed
            batch keeps the entries written before it ended.
          items: { $ref: '#/components/schemas/AnalysisEntry' }
        error: { anyOf: [{ $ref: '#/components/schemas/Problem' }, { type: 'null' }] }
        webhook: { $ref: '#/components/schemas/SubmittedWebhook' }
        attempts: { type: integer, minimum: 0 }
        enqueued_at: { type: string, format: date-time }
        started_at: { type: [string, 'null'], format: date-time }
        finished_at: { type: [string, 'null'], format: date-time }
    JobList:
      type: object
      required: [results, total, limit, from, next]
      properties:
        results: { type: array, items: { $ref: '#/components/schemas/Job' } }
        total: { type: integer }
        limit: { type: integer }
        from: { type: [string, 'null'], description: 'The cursor this page was asked from; null for the first page.' }
        next: { type: [string, 'null'], description: 'Cursor of the next page; null on the last.' }
