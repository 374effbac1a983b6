from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="MeshObject")



@_attrs_define
class MeshObject:
    """ 
        Attributes:
            vertices (list[list[float]]):
            faces (list[list[int]]):
     """

    vertices: list[list[float]]
    faces: list[list[int]]





    def to_dict(self) -> dict[str, Any]:
        vertices = []
        for vertices_item_data in self.vertices:
            vertices_item = vertices_item_data


            vertices.append(vertices_item)



        faces = []
        for faces_item_data in self.faces:
            faces_item = faces_item_data


            faces.append(faces_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "vertices": vertices,
            "faces": faces,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        vertices = []
        _vertices = d.pop("vertices")
        for vertices_item_data in (_vertices):
            vertices_item = cast(list[float], vertices_item_data)

            vertices.append(vertices_item)


        faces = []
        _faces = d.pop("faces")
        for faces_item_data in (_faces):
            faces_item = cast(list[int], faces_item_data)

            faces.append(faces_item)


        mesh_object = cls(
            vertices=vertices,
            faces=faces,
        )

        return mesh_object

