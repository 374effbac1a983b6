""" Contains all the data models used in inputs/outputs """

from .align import Align
from .alignment import Alignment
from .analysis_batch import AnalysisBatch
from .analysis_result import AnalysisResult
from .analysis_result_stopped import AnalysisResultStopped
from .animate_request import AnimateRequest
from .animation import Animation
from .annealing_analysis import AnnealingAnalysis
from .annealing_options import AnnealingOptions
from .auto_analysis import AutoAnalysis
from .auto_method import AutoMethod
from .auto_options import AutoOptions
from .computing import Computing
from .create_image_space import CreateImageSpace
from .create_mesh_space import CreateMeshSpace
from .create_polygon_space import CreatePolygonSpace
from .create_vector_space import CreateVectorSpace
from .cyclic_analysis import CyclicAnalysis
from .cyclic_options import CyclicOptions
from .delivery import Delivery
from .delivery_list import DeliveryList
from .delivery_status import DeliveryStatus
from .distance import Distance
from .evaluations import Evaluations
from .frame import Frame
from .gauss_newton_analysis import GaussNewtonAnalysis
from .gauss_newton_options import GaussNewtonOptions
from .health import Health
from .image_morph import ImageMorph
from .image_object import ImageObject
from .image_object_channels import ImageObjectChannels
from .interpolation import Interpolation
from .job import Job
from .job_event import JobEvent
from .job_event_event import JobEventEvent
from .job_list import JobList
from .job_status import JobStatus
from .keyframe import Keyframe
from .kind import Kind
from .least_squares_analysis import LeastSquaresAnalysis
from .linear_morph import LinearMorph
from .mesh_morph import MeshMorph
from .mesh_object import MeshObject
from .mode import Mode
from .morph_image_request import MorphImageRequest
from .morph_mesh_request import MorphMeshRequest
from .morph_polygon_request import MorphPolygonRequest
from .morph_result import MorphResult
from .morph_vector_request import MorphVectorRequest
from .no_align import NoAlign
from .no_options import NoOptions
from .obj_mesh import ObjMesh
from .one_off_webhook import OneOffWebhook
from .phase import Phase
from .ply_mesh import PlyMesh
from .png_image import PngImage
from .polygon_morph import PolygonMorph
from .polygon_object import PolygonObject
from .problem import Problem
from .problem_code import ProblemCode
from .progress import Progress
from .projection_analysis import ProjectionAnalysis
from .property_check import PropertyCheck
from .property_evidence import PropertyEvidence
from .property_evidence_parameters import PropertyEvidenceParameters
from .quality import Quality
from .sampled_base import SampledBase
from .sampled_synthesis import SampledSynthesis
from .space import Space
from .space_list import SpaceList
from .space_modes import SpaceModes
from .space_properties import SpaceProperties
from .submitted_webhook import SubmittedWebhook
from .synthesis import Synthesis
from .synthesis_batch import SynthesisBatch
from .synthesis_point import SynthesisPoint
from .synthesize_request import SynthesizeRequest
from .vector_object import VectorObject
from .webhook import Webhook
from .webhook_created import WebhookCreated
from .webhook_event import WebhookEvent
from .webhook_event_data import WebhookEventData
from .webhook_event_type import WebhookEventType
from .webhook_list import WebhookList
from .webhook_request import WebhookRequest

__all__ = (
    "Align",
    "Alignment",
    "AnalysisBatch",
    "AnalysisResult",
    "AnalysisResultStopped",
    "AnimateRequest",
    "Animation",
    "AnnealingAnalysis",
    "AnnealingOptions",
    "AutoAnalysis",
    "AutoMethod",
    "AutoOptions",
    "Computing",
    "CreateImageSpace",
    "CreateMeshSpace",
    "CreatePolygonSpace",
    "CreateVectorSpace",
    "CyclicAnalysis",
    "CyclicOptions",
    "Delivery",
    "DeliveryList",
    "DeliveryStatus",
    "Distance",
    "Evaluations",
    "Frame",
    "GaussNewtonAnalysis",
    "GaussNewtonOptions",
    "Health",
    "ImageMorph",
    "ImageObject",
    "ImageObjectChannels",
    "Interpolation",
    "Job",
    "JobEvent",
    "JobEventEvent",
    "JobList",
    "JobStatus",
    "Keyframe",
    "Kind",
    "LeastSquaresAnalysis",
    "LinearMorph",
    "MeshMorph",
    "MeshObject",
    "Mode",
    "MorphImageRequest",
    "MorphMeshRequest",
    "MorphPolygonRequest",
    "MorphResult",
    "MorphVectorRequest",
    "NoAlign",
    "NoOptions",
    "ObjMesh",
    "OneOffWebhook",
    "Phase",
    "PlyMesh",
    "PngImage",
    "PolygonMorph",
    "PolygonObject",
    "Problem",
    "ProblemCode",
    "Progress",
    "ProjectionAnalysis",
    "PropertyCheck",
    "PropertyEvidence",
    "PropertyEvidenceParameters",
    "Quality",
    "SampledBase",
    "SampledSynthesis",
    "Space",
    "SpaceList",
    "SpaceModes",
    "SpaceProperties",
    "SubmittedWebhook",
    "Synthesis",
    "SynthesisBatch",
    "SynthesisPoint",
    "SynthesizeRequest",
    "VectorObject",
    "Webhook",
    "WebhookCreated",
    "WebhookEvent",
    "WebhookEventData",
    "WebhookEventType",
    "WebhookList",
    "WebhookRequest",
)
